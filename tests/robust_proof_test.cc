// Robust box verdicts are proofs (MATH.md §13): `stable` only where branch and bound covers
// the whole box. Every box called stable is checked point by point on a grid by the
// independent 50-digit Routh decision (routh50.h); a box reaching just past the lag limit
// is never stable.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/analysis/robust_loop.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "routh50.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::LogUniform;
using testing::Routh;
using testing::Uniform;

RobustBox BoxOf(const Plant& p, double s_lo, double s_hi, const VectorXd& T_lo,
                const VectorXd& T_hi) {
  RobustBox b;
  b.B_ref = p.B;
  b.B_model = p.B_model;
  b.s_lo = VectorXd::Constant(p.n(), s_lo);
  b.s_hi = VectorXd::Constant(p.n(), s_hi);
  b.T_lo = T_lo;
  b.T_hi = T_hi;
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(p.n());
  return b;
}

// The 50-digit verdict at s and T (the loop matrix at that point, exactly as given).
Routh TruthAt(const RobustBox& b, const PhysicalGains& g, double s, const VectorXd& T) {
  RobustPoint th;
  th.s = VectorXd::Constant(b.n(), s);
  th.tau = T.cwiseInverse();
  th.friction = th.secant = th.slope = VectorXd::Zero(b.n());
  return testing::Decide50(RobustLoopMatrix(b, g, th));
}

// ≥ 200 random boxes (s and T ranges, one or two coupled axes): every box called stable is
// stable at every point of a 5 × 5 grid (corners included) by the 50-digit Routh decision,
// and every box whose worst point is proved unstable is unstable there at 50 digits.
TEST(RobustProof, StableBoxesAreStableAtEveryGridPointAtFiftyDigits) {
  std::mt19937 rng(3302);
  int boxes = 0, stable = 0, unstable = 0, undecided = 0, wrong = 0;
  for (int trial = 0; trial < 220; ++trial) {
    const int n = trial % 3 == 0 ? 2 : 1;
    const Plant p = testing::RandomPlant(rng, n);
    const ScaledGains sg = testing::RandomScaledGains(rng, n);
    const PhysicalGains g = ToPhysical(sg);
    const double s_lo = Uniform(rng, 0.5, 1.0), s_hi = s_lo * Uniform(rng, 1.0, 2.0);
    const double spread = LogUniform(rng, 1.01, 30.0);
    const RobustBox b = BoxOf(p, s_lo, s_hi, p.T / spread, p.T * (trial % 2 ? spread : 1.0));
    const RobustExactResult r = AnalyzeRobustExact(b, g);
    ++boxes;
    if (r.stable) {
      ++stable;
      for (int i = 0; i <= 4; ++i)
        for (int j = 0; j <= 4; ++j) {
          const double s = s_lo + (s_hi - s_lo) * i / 4.0;
          VectorXd T(n);
          for (int a = 0; a < n; ++a)
            T[a] = b.T_lo[a] * std::pow(b.T_hi[a] / b.T_lo[a], j / 4.0);
          if (TruthAt(b, g, s, T) == Routh::kUnstable) {
            ++wrong;
            ADD_FAILURE() << "trial " << trial << ": box called stable, unstable at s = " << s;
          }
        }
    } else if (r.worst_verdict == HurwitzVerdict::Decision::kUnstable) {
      ++unstable;
      EXPECT_EQ(testing::Decide50(RobustLoopMatrix(b, g, r.worst)), Routh::kUnstable)
          << "trial " << trial;
    } else {
      ++undecided;
      if (std::getenv("ADRCERT_ROBUST_STATS"))
        std::printf("undecided %d (n = %d): %s, %d cells, %g uncovered, alpha %g\n", trial, n,
                    r.proof_note.c_str(), r.cells, r.uncovered_share, r.spectral_abscissa);
    }
  }
  std::printf("[robust boxes] %d boxes: %d proved stable, %d proved not stable, %d undecided, "
              "%d wrong\n",
              boxes, stable, unstable, undecided, wrong);
  EXPECT_GE(boxes, 200);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(stable, 20);
  EXPECT_GE(unstable, 20);
}

// A lag box that reaches a factor 1 + ε past the proved lag limit T_max (ε from 1e-2 to
// 1e-6): the box holds unstable lags, so it is never stable, and where the search's worst
// point is proved unstable the 50-digit decision agrees.
TEST(RobustProof, LagBoxPastTheLimitIsNeverStable) {
  std::mt19937 rng(3303);
  int boxes = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Plant p = testing::RandomPlant(rng, 1);
    const ScaledGains sg = testing::RandomScaledGains(rng, 1);
    const TimeConstantLimit lim = MaxStableTimeConstant(p, sg, DisturbanceCompensation::kObserver);
    if (lim.status != TimeConstantLimit::Status::kFound) continue;
    const double eps = std::pow(10.0, -2.0 - 4.0 * (trial % 5) / 4.0);
    const RobustBox b = BoxOf(p, 1.0, 1.0, lim.T_max / 3.0, lim.T_max * (1.0 + eps));
    const PhysicalGains g = ToPhysical(sg);
    const RobustExactResult r = AnalyzeRobustExact(b, g);
    EXPECT_FALSE(r.stable) << "trial " << trial << ", eps = " << eps;
    if (r.worst_verdict == HurwitzVerdict::Decision::kUnstable) {
      EXPECT_EQ(testing::Decide50(RobustLoopMatrix(b, g, r.worst)), Routh::kUnstable);
    }
    ++boxes;
  }
  EXPECT_GE(boxes, 30);
}

}  // namespace
}  // namespace adrcert
