#pragma once
// Random friction scenarios for the soundness tests of the value-bounded bounds (docs/theory.md
// §12): random plant (coupled B for n = 2), bandwidth gains with ωT in [0.02, 0.1], Coulomb
// friction with random fc and ft up to 1e3, h_u none / reference / estimate by trial, a sine
// q, slow or fast sine references; continuous mode, run for 30 slowest time constants.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/model/scenario.h"
#include "test_util.h"

namespace adrcert::testing {

/// Empty when the drawn loop is not stable (α ≥ 0).
inline std::optional<Scenario> RandomFrictionScenario(std::mt19937& rng, int trial) {
  using Eigen::VectorXd;
  const int n = 1 + trial % 2;
  Scenario s = DefaultScenario();
  s.plant = RandomPlant(rng, n);
  s.plant.T = VectorXd::Constant(n, LogUniform(rng, 1e-3, 2e-2));
  s.gains = BandwidthGains(n, LogUniform(rng, 0.02, 0.1) / s.plant.T[0], LogUniform(rng, 0.3, 1.0));
  s.weights = IdentityWeights(n);
  s.simulation = SimulationSettings{};
  for (VectorXd* v : {&s.simulation.x1, &s.simulation.x2, &s.simulation.u, &s.simulation.z1,
                      &s.simulation.z2, &s.simulation.z3})
    *v = VectorXd::Zero(n);
  Friction f;
  f.fc = VectorXd(n);
  for (int i = 0; i < n; ++i) f.fc[i] = LogUniform(rng, 1e-3, 1.0);
  f.ft = LogUniform(rng, 1.0, 1e3);
  s.disturbance.friction = f;
  const int hu = trial % 3;
  s.compensation.h_u = hu == 0   ? HuDesign::kNone
                       : hu == 1 ? HuDesign::kReference
                                 : HuDesign::kEstimate;
  s.compensation.fc = f.fc;
  s.compensation.ft = f.ft;
  std::vector<AxisTrajectory> axes(n);
  SineComponent q{VectorXd(n), VectorXd(n), VectorXd::Zero(n)};
  const double wcl = s.gains.kappa * s.gains.omega;
  for (int i = 0; i < n; ++i) {
    axes[i].amplitude = LogUniform(rng, 0.01, 1.0);
    axes[i].omega = LogUniform(rng, 0.02, trial % 4 < 2 ? 0.2 : 2.0) * wcl;
    q.amplitude[i] = LogUniform(rng, 1e-3, 0.3);
    q.omega[i] = LogUniform(rng, 0.1, 3.0) * wcl;
  }
  s.trajectory = Trajectory(axes);
  s.disturbance.q = DisturbanceSignal{{q}};
  const double alpha =
      AnalyzeExactStability(s.plant, s.physical(), s.compensation.w_c).spectral_abscissa;
  if (!(alpha < 0.0)) return std::nullopt;
  s.simulation.t_final = std::min(30.0 / std::abs(alpha), 60.0);
  s.simulation.output_rate = 1.0 / s.simulation.t_final;
  return s;
}

}  // namespace adrcert::testing
