// Robust box verdicts are proofs (docs/theory.md §13): `stable` only where branch and bound covers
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
#include "adrcert/numerics/interval_search.h"
#include "analysis/robust_cover.h"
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

// A covering that only decides (decide_only, used by the ω-set proofs) ends once it cannot
// succeed, and so must reach the same `covered` as the full covering: ≥ 100 random boxes
// (one or two coupled axes, lag ranges from 0 or not, s ranges) at a random ω of the
// scenario's own scale, both outcomes among them.
TEST(RobustProof, ADecidingCoveringReachesTheFullCoveringsVerdict) {
  std::mt19937 rng(3306);
  int boxes = 0, covered = 0, not_covered = 0, fewer_cells = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const int n = trial % 3 == 0 ? 2 : 1;
    const Plant p = testing::RandomPlant(rng, n);
    const ScaledGains sg = testing::RandomScaledGains(rng, n);
    const double s_lo = Uniform(rng, 0.5, 1.0), s_hi = s_lo * Uniform(rng, 1.0, 2.0);
    const VectorXd T_lo =
        trial % 2 ? VectorXd(p.T / LogUniform(rng, 1.01, 30.0)) : VectorXd(VectorXd::Zero(n));
    const RobustBox b = BoxOf(p, s_lo, s_hi, T_lo, p.T);
    const PhysicalGains g = ToPhysical(sg);
    const internal::RobustCover full = internal::CoverRobustBox(b, g, 256);
    const internal::RobustCover decided = internal::CoverRobustBox(b, g, 256, {}, true);
    EXPECT_EQ(decided.covered, full.covered) << "trial " << trial << ": " << full.note;
    ++boxes;
    (full.covered ? covered : not_covered) += 1;
    fewer_cells += decided.cells < full.cells;
  }
  std::printf("[deciding covering] %d boxes: %d covered, %d not; %d decided in fewer cells\n",
              boxes, covered, not_covered, fewer_cells);
  EXPECT_GE(boxes, 100);
  EXPECT_GE(covered, 10);
  EXPECT_GE(not_covered, 10);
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

// Boxes holding an unstable band of lags between stable corners. One axis with w_c off has
// an ω set in pieces, (0, a] ∪ [b, c] (its crossings); by the ωT scaling the loop at ω0 with
// the lag T is the loop at ω0·T/T0 with T0, so the lags T0·[a, b]/ω0 form an unstable band
// between the stable lags below and above. A box from inside the first piece to inside the
// second holds the band (from a few % of its range up): it is never stable, the band's
// middle is unstable at 50 digits, and where the verdict is proved not stable (the search's
// worst point proved unstable) the 50-digit decision agrees there.
TEST(RobustProof, InteriorLagBandsAreNeverStable) {
  std::mt19937 rng(3304);
  int boxes = 0, decided = 0;
  double narrowest = 1.0;
  for (int trial = 0; trial < 3000 && boxes < 40; ++trial) {
    Plant p = testing::RandomPlant(rng, 1);
    if (trial % 3 == 1) p.B_model(0, 0) *= Uniform(rng, 0.5, 2.0);
    ScaledGains sg = trial % 2 ? BandwidthGains(1, 1.0, LogUniform(rng, 1e-3, 10.0))
                               : testing::RandomScaledGains(rng, 1);
    if (trial % 2 == 0) {  // an observer near its Hurwitz boundary k3 = k1·k2
      sg.k1[0] = Uniform(rng, 2.0, 4.0);
      sg.k2[0] = Uniform(rng, 2.0, 4.0);
      sg.k3[0] = sg.k1[0] * sg.k2[0] * Uniform(rng, 0.97, 0.9999);
    }
    LogScanOptions scan;
    scan.lo = 1e-3 / p.T[0];
    scan.hi = 1e5 / p.T[0];
    const IntervalSet set = StableOmegaIntervals(p, sg, DisturbanceCompensation::kOff, scan);
    if (set.intervals.size() < 2 || !set.intervals[0].hi || !set.intervals[1].hi) continue;
    if (set.intervals[0].interior != kInteriorByCrossings ||
        set.intervals[1].interior != kInteriorByCrossings)
      continue;
    const double a = *set.intervals[0].hi, b = set.intervals[1].lo, c = *set.intervals[1].hi;
    const double w0 = Uniform(rng, 0.5, 2.0) * b;  // the box's gains
    sg.omega = w0;
    const PhysicalGains g = ToPhysical(sg);
    // Lags: from a/3 (first piece) to a point of the second piece, up to near its top.
    const double top = b * std::pow(c / b, Uniform(rng, 0.3, 0.9));
    RobustBox box = BoxOf(p, 1.0, 1.0, VectorXd::Constant(1, p.T[0] * (a / 3.0) / w0),
                          VectorXd::Constant(1, p.T[0] * top / w0));
    box.w_c = DisturbanceCompensation::kOff;
    const double band_share = (b - a) / (top - a / 3.0);
    narrowest = std::min(narrowest, band_share);
    // The construction: the band's middle is unstable, both lag ends stable, at 50 digits.
    const double mid = std::sqrt(a * b);
    ASSERT_EQ(TruthAt(box, g, 1.0, VectorXd::Constant(1, p.T[0] * mid / w0)), Routh::kUnstable)
        << "trial " << trial;
    ASSERT_EQ(TruthAt(box, g, 1.0, box.T_lo), Routh::kStable) << "trial " << trial;
    ASSERT_EQ(TruthAt(box, g, 1.0, box.T_hi), Routh::kStable) << "trial " << trial;
    const RobustExactResult r = AnalyzeRobustExact(box, g);
    EXPECT_FALSE(r.stable) << "trial " << trial << ", band share " << band_share;
    if (r.worst_verdict == HurwitzVerdict::Decision::kUnstable) {
      ++decided;
      EXPECT_EQ(testing::Decide50(RobustLoopMatrix(box, g, r.worst)), Routh::kUnstable)
          << "trial " << trial;
    }
    ++boxes;
  }
  std::printf("[lag band boxes] %d boxes (narrowest band %.3g of the lag range), %d proved "
              "not stable\n",
              boxes, narrowest, decided);
  EXPECT_GE(boxes, 30);
  EXPECT_GE(decided, 0.9 * boxes);
}

// The robust ω sets the covering proves (interior "covering"): every ω on a log grid of the
// interval, ends included, is stable at every point of a 5 × 5 box grid at 50 digits, and
// the end's outside point holds an unstable point (the search's worst point, proved), and
// the box verdict at ω inside the set and at its end says stable.
TEST(RobustProof, ProvedOmegaSetsHoldAtFiftyDigits) {
  std::mt19937 rng(3305);
  int proved = 0, sets = 0, verdicts = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const Plant p = testing::RandomPlant(rng, 1);
    const ScaledGains sg = BandwidthGains(1, 1.0, LogUniform(rng, 0.02, 1.0));
    const double s_lo = Uniform(rng, 0.6, 1.0), s_hi = s_lo * Uniform(rng, 1.0, 1.6);
    const double T_lo = trial % 3 == 0 ? 0.0 : p.T[0] / LogUniform(rng, 1.5, 20.0);
    const RobustBox b = BoxOf(p, s_lo, s_hi, VectorXd::Constant(1, T_lo), p.T);
    LogScanOptions scan;
    scan.lo = 1e-2 / p.T[0];
    scan.hi = 1e3 / p.T[0];
    const IntervalSet set = RobustExactOmegaIntervals(b, sg, scan);
    ++sets;
    for (const Interval& iv : set.intervals) {
      if (iv.interior != kInteriorByCovering) continue;
      ++proved;
      const double hi = iv.hi ? *iv.hi : scan.hi;
      for (int k = 0; k <= 6; ++k) {
        ScaledGains g = sg;
        g.omega = iv.lo * std::pow(hi / iv.lo, k / 6.0);
        const PhysicalGains pg = ToPhysical(g);
        for (int i = 0; i <= 4; ++i)
          for (int j = 0; j <= 4; ++j) {
            const double s = s_lo + (s_hi - s_lo) * i / 4.0;
            const double T = T_lo > 0.0 ? T_lo * std::pow(p.T[0] / T_lo, j / 4.0)
                                        : p.T[0] * j / 4.0 + 1e-9 * p.T[0];
            EXPECT_EQ(TruthAt(b, pg, s, VectorXd::Constant(1, T)), Routh::kStable)
                << "trial " << trial << ", omega " << g.omega << ", s " << s << ", T " << T;
          }
      }
      // One answer per question: the box verdict (certify's) at ω inside the proved set, and
      // at its proved end, is stable.
      for (const double w : {std::sqrt(iv.lo * hi), hi}) {
        ScaledGains g = sg;
        g.omega = w;
        const RobustExactResult r = AnalyzeRobustExact(b, ToPhysical(g));
        EXPECT_TRUE(r.stable) << "trial " << trial << ", omega " << w << ": " << r.proof_note;
        ++verdicts;
      }
      if (iv.hi) {
        ASSERT_TRUE(iv.verified && iv.hi_outside) << "trial " << trial;
        ScaledGains g = sg;
        g.omega = *iv.hi_outside;
        const RobustExactResult r = AnalyzeRobustExact(b, ToPhysical(g));
        ASSERT_EQ(r.worst_verdict, HurwitzVerdict::Decision::kUnstable) << "trial " << trial;
        EXPECT_EQ(testing::Decide50(RobustLoopMatrix(b, ToPhysical(g), r.worst)),
                  Routh::kUnstable)
            << "trial " << trial;
      }
    }
  }
  std::printf("[robust omega sets] %d sets, %d intervals proved by covering\n", sets, proved);
  EXPECT_GE(proved, 9);
  EXPECT_GE(verdicts, 18);
}

}  // namespace
}  // namespace adrcert
