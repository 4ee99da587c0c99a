#include "adrcert/loop_model.h"

#include <cmath>

#include "adrcert/scenario.h"

namespace adrcert {

StateFunction FrictionFunction(const Eigen::VectorXd& fc, double ft) {
  StateFunction f;
  const int n = static_cast<int>(fc.size());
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
  return q;
}

LoopModel MakeLoopModel(const Scenario& s) {
  LoopModel m;
  if (s.disturbance.friction)
    m.h = FrictionFunction(s.disturbance.friction->fc, s.disturbance.friction->ft);
  switch (s.compensation.h_u) {
    case HuDesign::kNone:
      break;
    case HuDesign::kReference:
      m.h2 = FrictionFunction(s.compensation.fc, s.compensation.ft);
      break;
    case HuDesign::kEstimate:
      m.h1 = FrictionFunction(s.compensation.fc, s.compensation.ft);
      break;
  }
  if (s.disturbance.q) m.q = SumOfSines(s.disturbance.q->components);
  return m;
}

}  // namespace adrcert
