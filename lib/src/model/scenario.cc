#include "adrcert/model/scenario.h"

namespace adrcert {

const char* ToString(GainsForm form) { return form == GainsForm::kScaled ? "scaled" : "physical"; }

Scenario ScenarioWithDefaults(const Plant& plant) {
  Scenario s;
  s.plant = plant;
  const int n = s.n();
  s.weights = IdentityWeights(n);
  s.trajectory = Trajectory(std::vector<AxisTrajectory>(n));  // sin(10 t) per axis
  for (Eigen::VectorXd* v : {&s.simulation.x1, &s.simulation.x2, &s.simulation.u, &s.simulation.z1,
                             &s.simulation.z2, &s.simulation.z3})
    *v = Eigen::VectorXd::Zero(n);
  s.compensation.fc = Eigen::VectorXd::Zero(n);
  return s;
}

Scenario DefaultScenario() {
  Scenario s = ScenarioWithDefaults(
      MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 0.1)));
  s.gains_form = GainsForm::kScaled;
  s.gains = BandwidthGains(1, 1.0, 0.01);
  return s;
}

}  // namespace adrcert
