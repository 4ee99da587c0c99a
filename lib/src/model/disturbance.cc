#include "adrcert/model/disturbance.h"

namespace adrcert {

Eigen::VectorXd DisturbanceSignal::AmplitudeBound() const {
  Eigen::VectorXd b =
      Eigen::VectorXd::Zero(components.empty() ? 0 : components[0].amplitude.size());
  for (const SineComponent& c : components) b += c.amplitude.cwiseAbs();
  return b;
}

Eigen::VectorXd DisturbanceSignal::RateBound() const {
  Eigen::VectorXd b =
      Eigen::VectorXd::Zero(components.empty() ? 0 : components[0].amplitude.size());
  for (const SineComponent& c : components)
    b += c.amplitude.cwiseAbs().cwiseProduct(c.omega.cwiseAbs());
  return b;
}

}  // namespace adrcert
