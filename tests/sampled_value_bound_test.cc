// The sampled loop's value-bounded bound (sampled_value_bound.h, docs/theory.md §10, §12): its
// h → 0 limit against the continuous exogenous-input loop, and soundness against the
// simulator's sampled mode over random friction scenarios.
#include "adrcert/analysis/sampled_value_bound.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/value_bound.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"
#include "friction_scenarios.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Only a plant-side disturbance |d| ≤ 1: as h → 0 the sampled bound tends to the
// continuous ‖g_{e1←d}‖₁ of the exogenous-input loop (a different construction: ZOH maps,
// ℓ1 sums and quadrature against the continuous impulse response).
TEST(SampledValueBound, TendsToTheContinuousBoundAsThePeriodShrinks) {
  const Plant p = MakePlant(MatrixXd::Constant(1, 1, 2.0), VectorXd::Constant(1, 0.01));
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 5.0, 0.5));
  const ExogenousLoop L = MakeExogenousLoop(p, g, DisturbanceCompensation::kObserver);
  const double cont = ComputeImpulseL1(L.A, L.G, 1).norms(0, 1);
  SampledValueInputs in;
  in.xd1 = in.xd2 = in.xd3 = in.compensation = in.compensation_rate = VectorXd::Zero(1);
  in.plant = VectorXd::Ones(1);
  double prev_gap = 1e300;
  for (double h : {1e-3, 2.5e-4, 6.25e-5}) {
    for (bool delay : {false, true}) {
      const SampledValueBound b = ComputeSampledValueBound(
          p, g, DisturbanceCompensation::kObserver,
          SampledLoop{h, ObserverDiscretization::kZeroOrderHold, delay}, in);
      ASSERT_TRUE(b.stable && b.converged) << h;
      EXPECT_GE(b.peak_e1[0], b.at_samples_e1[0]);
      if (!delay) {
        const double gap = std::abs(b.peak_e1[0] / cont - 1.0);
        EXPECT_LT(gap, prev_gap) << h;
        prev_gap = gap;
      }
    }
  }
  EXPECT_LT(prev_gap, 5e-3);
}

// Random sampled scenarios (friction with random fc and ft up to 1e3, sine q, slow and fast
// references, coupled B, every h_u design, ZOH and Euler observers, with and without the
// delay, 16-bit encoders): the simulated tail never exceeds the reported bound.
TEST(SampledValueBound, SoundOverRandomSampledScenarios) {
  std::mt19937 rng(99);
  int checked = 0;
  for (int trial = 0; checked < 60 && trial < 300; ++trial) {
    std::optional<Scenario> drawn = testing::RandomFrictionScenario(rng, trial);
    if (!drawn) continue;
    Scenario& s = *drawn;
    const int n = s.n();
    s.simulation.mode = SimulationSettings::Mode::kSampled;
    s.simulation.sample_rate = testing::LogUniform(rng, 20.0, 200.0) * s.gains.omega;
    s.simulation.observer = trial % 4 == 3 ? ObserverDiscretization::kForwardEuler
                                           : ObserverDiscretization::kZeroOrderHold;
    s.simulation.delay = trial % 3 == 1;
    s.simulation.encoder_bits = trial % 5 == 0 ? 16 : 0;
    const CrosscheckSummary r = Crosscheck(s);
    if (r.simulated.status != SimulationResult::Status::kOk || r.transient_factor > 1e-3) continue;
    if (r.peak.status == PeakBound::Status::kNotApplicable) continue;
    ++checked;
    for (int i = 0; i < n; ++i)
      EXPECT_GE(r.peak.peak_e1[i], r.simulated.tail_max_abs_e1[i])
          << "trial " << trial << " axis " << i;
  }
  EXPECT_GE(checked, 60);
}

}  // namespace
}  // namespace adrcert
