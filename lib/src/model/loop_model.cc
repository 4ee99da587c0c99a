#include "adrcert/model/loop_model.h"

#include <algorithm>
#include <cmath>

namespace adrcert {

StateFunction FrictionFunction(const Eigen::VectorXd& fc_level, double ft, FrictionSign sign) {
  StateFunction f;
  const int n = static_cast<int>(fc_level.size());
  // h(b) = −fc·tanh(ft·b) opposes motion (docs/theory.md §9); the paper prints +fc·tanh(ft·b).
  const Eigen::VectorXd fc =
      sign == FrictionSign::kOpposesMotion ? Eigen::VectorXd(-fc_level) : fc_level;
  f.value = [fc, ft, n](const double*, const double* b, double* out) {
    for (int i = 0; i < n; ++i) out[i] = fc[i] * std::tanh(ft * b[i]);
  };
  f.jacobian = [fc, ft, n](const double*, const double* b, Eigen::MatrixXd& da,
                           Eigen::MatrixXd& db) {
    da = Eigen::MatrixXd::Zero(n, n);
    db = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) {
      const double th = std::tanh(ft * b[i]);
      db(i, i) = fc[i] * ft * (1.0 - th * th);
    }
  };
  f.max_slope = n > 0 ? fc.cwiseAbs().maxCoeff() * ft : 0.0;  // tanh is steepest at 0
  return f;
}

DisturbanceFunction SumOfSines(std::vector<SineComponent> comps) {
  DisturbanceFunction q;
  if (comps.empty()) return q;
  const int n = static_cast<int>(comps.front().amplitude.size());
  q.value = [comps, n](const double*, const double*, const double*, double t, double* out) {
    for (int i = 0; i < n; ++i) out[i] = 0.0;
    for (const SineComponent& c : comps)
      for (int i = 0; i < n; ++i) out[i] += c.amplitude[i] * std::sin(c.omega[i] * t + c.phase[i]);
  };
  q.jacobian = [comps, n](const double*, const double*, const double*, double t,
                          Eigen::MatrixXd& dx1, Eigen::MatrixXd& dx2, Eigen::MatrixXd& du,
                          Eigen::VectorXd& dt) {
    dx1 = dx2 = du = Eigen::MatrixXd::Zero(n, n);
    dt = Eigen::VectorXd::Zero(n);
    for (const SineComponent& c : comps)
      for (int i = 0; i < n; ++i)
        dt[i] += c.amplitude[i] * c.omega[i] * std::cos(c.omega[i] * t + c.phase[i]);
  };
  for (const SineComponent& c : comps)
    if (c.omega.size() > 0) q.max_frequency = std::max(q.max_frequency, c.omega.cwiseAbs().maxCoeff());
  return q;
}

}  // namespace adrcert
