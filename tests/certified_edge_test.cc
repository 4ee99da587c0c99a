// The optimized certificate's ω set from one SDP (analysis/certified_edge.cc) against the
// scan-and-bisection oracle, and the ωT argument it rests on checked by the independent
// verification.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>

#include "adrcert/analysis/certified_edge.h"
#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/exact_stability.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Edges {
  double sdp = 0.0, bisection = 0.0;
};

Edges BothEdges(const Plant& plant, const ScaledGains& g) {
  LogScanOptions scan;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const IntervalSet one = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  scan.points_per_decade = 10;
  const IntervalSet bis = OptimizedCertificateOmegaIntervalsByBisection(plant, g, exact, scan);
  Edges e;
  if (one.sup()) e.sdp = *one.sup();
  if (bis.sup()) e.bisection = *bis.sup();
  return e;
}

TEST(CertifiedEdge, PaperPlantReferenceValues) {
  // Paper plant (docs/theory.md §9: B = 1, T = 0.1 s, Table 1 gains): the optimized block-diagonal
  // edges that the bisection gives (robust_test's hierarchy quotes 24.752, 14.928, 1.230).
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const double expected[] = {24.7516976844, 14.927760944, 1.22989472467};
  const double kappas[] = {0.01, 0.1, 1.0};
  for (int i = 0; i < 3; ++i) {
    const Edges e = BothEdges(plant, BandwidthGains(1, 1.0, kappas[i]));
    EXPECT_NEAR(e.sdp / expected[i], 1.0, 1e-7) << kappas[i];
    EXPECT_NEAR(e.sdp / e.bisection, 1.0, 1e-7) << kappas[i];
  }
}

TEST(CertifiedEdge, TheBarrierConvergesOnThePaperPlant) {
  // Paper plant, κ = 0.1 … 10: near the end of the path the Newton Hessian's diagonal spans
  // eight decades and its unscaled LDLᵀ met a pivot that cancelled to zero; the path then
  // spent its 300-step budget raising t without moving and the end
  // was only a lower bracket. With the Jacobi-scaled retry (numerics/damped_newton.h) and
  // the path stopped at an unsolvable Hessian, every one converges well within the budget
  // and its end is the bisection's.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  for (const double kappa : {0.1, 1.0, 3.0, 10.0}) {
    const ScaledGains g = BandwidthGains(1, 1.0, kappa);
    LogScanOptions scan;
    const IntervalSet exact =
        StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
    const CertifiedEdge e = OptimizedCertifiedEdge(plant, g, scan.hi, exact.sup().value_or(0.0));
    ASSERT_EQ(e.status, CertifiedEdge::Status::kFound) << kappa;
    EXPECT_TRUE(e.converged) << kappa;
    EXPECT_LT(e.newton_steps, 200) << kappa;
    const Edges both = BothEdges(plant, g);
    EXPECT_NEAR(e.omega / both.bisection, 1.0, 1e-7) << kappa;
  }
}

TEST(CertifiedEdge, AgreesWithTheBisectionOnRandomPlants) {
  // n = 1 and 2, coupled B over four decades of scale, T over two decades, κ over two:
  // the one-SDP edge equals the bisection's to 1e-7 relative (the requirement).
  std::mt19937 rng(1313);
  int compared = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    // Half with the bandwidth tuning, half with random Hurwitz K̄ (some near the boundary).
    ScaledGains g = trial % 4 < 2 ? BandwidthGains(n, 1.0, testing::LogUniform(rng, 0.03, 3.0))
                                  : testing::RandomScaledGains(rng, n);
    const Edges e = BothEdges(plant, g);
    if (e.bisection == 0.0) {
      EXPECT_EQ(e.sdp, 0.0) << trial;
      continue;
    }
    EXPECT_NEAR(e.sdp / e.bisection, 1.0, 1e-7) << trial;
    ++compared;
  }
  EXPECT_GE(compared, 20);
}

// The edge's certificate, carried to f·ω_c as P(ω_c)·f⁴ (the same P̂ in the ω-free
// coordinates), passes the independent re-verification at each f, and the existence test finds
// none 1e-5 above the edge.
void ExpectVerifiedEdge(const Plant& plant, const ScaledGains& g, const CertifiedEdge& e, int trial,
                        std::initializer_list<double> fractions) {
  for (double f : fractions) {
    ScaledGains at = g;
    at.omega = f * e.omega;
    const double s = f * f * f * f;
    EXPECT_TRUE(VerifyCertificate(plant, at, e.Pc * s, e.Po * s).certified())
        << trial << " at " << f << " omega_c";
  }
  CertificateSearcher searcher(plant, g);
  EXPECT_NE(searcher.Exists(e.omega * (1 + 1e-5)), Verdict::kProved) << trial;
}

TEST(CertifiedEdge, OneCertificateCoversEveryOmegaBelowTheEdge) {
  // The ωT argument: the end's certificate, carried to ω < ω_c as P(ω) = P(ω_c)·(ω/ω_c)⁴
  // (the same P̂ in the ω-free coordinates), passes the independent re-verification at
  // every ω down to 1e-6·ω_c, and above the edge the existence test finds none.
  std::mt19937 rng(77);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    const ScaledGains g = BandwidthGains(n, 1.0, testing::LogUniform(rng, 0.03, 3.0));
    const CertifiedEdge e = OptimizedCertifiedEdge(plant, g, 1e6);
    ASSERT_EQ(e.status, CertifiedEdge::Status::kFound) << trial;
    ExpectVerifiedEdge(plant, g, e, trial, {1.0, 0.999, 0.9, 0.5, 0.1, 1e-2, 1e-4, 1e-6});
  }
}

TEST(CertifiedEdge, NearTheHurwitzBoundaryTheBarrierReachesTheEdge) {
  // Observer K̄ = (3, 3, 8.99), 0.1 % inside the Hurwitz boundary K̄1K̄2 > K̄3. The barrier
  // used to stop 4.5 decades inside the edge (8e-8 against 3.05e-3 rad/s) while claiming its
  // gap: its Newton Hessians' LDLᵀ turned indefinite (scaled eigenvalues 1e-8 … 4 and one
  // −2e-16), the negative λ² passed as "stationary", and t was raised without a step. With
  // the pivots checked and the step from the QR of the Hessian's square root there
  // (numerics/damped_newton.h), the path converges at the edge from any scaling reference,
  // the set needs no existence test (evaluations = 1), and its end carries a verified
  // certificate at or above the bisection's: that oracle's existence tests are noisy this
  // close to the boundary (a cold start does not certify even the SDP's verified end), so
  // it lands ~5e-7 lower.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  g.k3[0] = 8.99;
  LogScanOptions scan;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const IntervalSet set = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  ASSERT_TRUE(set.sup());
  EXPECT_EQ(set.evaluations, 1);
  for (const double omega_ref : {1e-3, 1.0, *exact.sup()}) {
    const CertifiedEdge e = OptimizedCertifiedEdge(plant, g, scan.hi, omega_ref);
    ASSERT_EQ(e.status, CertifiedEdge::Status::kFound) << omega_ref;
    EXPECT_TRUE(e.converged) << omega_ref;
    EXPECT_NEAR(e.omega / *set.sup(), 1.0, 1e-9) << omega_ref;
    ScaledGains at = g;
    at.omega = e.omega;
    EXPECT_TRUE(VerifyCertificate(plant, at, e.Pc, e.Po).certified()) << omega_ref;
  }
  const Edges both = BothEdges(plant, g);
  ASSERT_GT(both.bisection, 0.0);
  EXPECT_GE(*set.sup(), both.bisection * (1.0 - 1e-8));
  EXPECT_LT(*set.sup(), both.bisection * (1.0 + 1e-6));
}

TEST(CertifiedEdge, AnEndShortOfTheEdgeMovesUpToIt) {
  // Four coupled axes, the full SDP: its 300 steps used to end ~1e-7 inside the edge (they
  // now converge, and the existence test's move up is not needed); either way the reported
  // end is certified and the existence test finds none 1e-6 above it.
  MatrixXd B(4, 4);
  B << 1.0, 0.2, 0.0, 0.1, 0.2, 1.5, 0.1, 0.0, 0.0, 0.1, 0.8, 0.2, 0.1, 0.0, 0.2, 1.2;
  const Plant plant = MakePlant(B, VectorXd::Constant(4, 0.1));
  const ScaledGains g = BandwidthGains(4, 1.0, 0.1);
  LogScanOptions scan;
  scan.relative_tolerance = 1e-8;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  // The axes are alike (one T, one K̄): reduced, the edge is the one-axis SDP's
  // (AlikeAxesReduceToOneAxis). This test is about the full SDP's end.
  CertificateSearchOptions full_sdp;
  full_sdp.reduce_axes = false;
  const IntervalSet set = OptimizedCertificateOmegaIntervals(plant, g, exact, scan, full_sdp);
  ASSERT_TRUE(set.sup());
  const CertifiedEdge raw = OptimizedCertifiedEdge(plant, g, scan.hi, *exact.sup(), false);
  ASSERT_EQ(raw.status, CertifiedEdge::Status::kFound);
  EXPECT_EQ(raw.reduction, CertifiedEdge::Reduction::kNone);
  EXPECT_GE(*set.sup(), raw.omega);
  CertificateSearcher searcher(plant, g);
  EXPECT_EQ(searcher.Exists(*set.sup()), Verdict::kProved);
  EXPECT_NE(searcher.Exists(*set.sup() * (1.0 + 1e-6)), Verdict::kProved);
  // The one-axis edge of the same gains (B0 = B: the axes decouple in modal coordinates).
  EXPECT_NEAR(*set.sup() / 14.927760742, 1.0, 1e-7);
  const IntervalSet reduced = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  ASSERT_TRUE(reduced.sup());
  EXPECT_NEAR(*reduced.sup() / *set.sup(), 1.0, 1e-7);
}

// A well-conditioned coupled B (cond ≲ 4): the diagonal scaled by 0.2 … 5, off-diagonal
// entries up to 0.2 of the geometric mean of their diagonal pair.
MatrixXd CoupledB(std::mt19937& rng, int n) {
  MatrixXd B(n, n);
  VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = testing::LogUniform(rng, 0.2, 5.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      B(i, j) = i == j ? d[i] : testing::Uniform(rng, -0.2, 0.2) * std::sqrt(d[i] * d[j]);
  return B;
}

// Axis i of the gains alone.
ScaledGains AxisOf(const ScaledGains& g, int i) {
  ScaledGains a = g;
  for (VectorXd* k : {&a.k1, &a.k2, &a.k3, &a.kp, &a.kd}) *k = VectorXd::Constant(1, (*k)[i]);
  return a;
}

TEST(CertifiedEdge, AlikeAxesReduceToOneAxis) {
  // Every axis with the same T and K̄, B coupled: the n-axis edge is the one-axis edge with
  // B = 1 (certified_edge.cc: the Kronecker lift P̄ ⊗ (BBᵀ)⁻¹ and the compression to
  // {x ⊗ v}). The full SDP over all n axes, an independent construction, ends within 1e-7 of it.
  std::mt19937 rng(2026);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 2;
    const double T = testing::LogUniform(rng, 1e-3, 1.0);
    const Plant plant = MakePlant(CoupledB(rng, n), VectorXd::Constant(n, T));
    const ScaledGains one_axis = trial % 2 == 0
                                     ? BandwidthGains(1, 1.0, testing::LogUniform(rng, 0.03, 3.0))
                                     : testing::RandomScaledGains(rng, 1);
    ScaledGains g = one_axis;
    for (VectorXd* k : {&g.k1, &g.k2, &g.k3, &g.kp, &g.kd}) *k = VectorXd::Constant(n, (*k)[0]);
    const CertifiedEdge red = OptimizedCertifiedEdge(plant, g, 1e6);
    ASSERT_EQ(red.status, CertifiedEdge::Status::kFound) << trial;
    EXPECT_EQ(red.reduction, CertifiedEdge::Reduction::kIdenticalAxes) << trial;
    const CertifiedEdge one = OptimizedCertifiedEdge(
        MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, T)), one_axis, 1e6);
    ASSERT_EQ(one.status, CertifiedEdge::Status::kFound) << trial;
    EXPECT_NEAR(red.omega / one.omega, 1.0, 1e-9) << trial;
    EXPECT_EQ(red.converged, one.converged) << trial;
    const CertifiedEdge full = OptimizedCertifiedEdge(plant, g, 1e6, 0.0, /*reduce_axes=*/false);
    ASSERT_EQ(full.status, CertifiedEdge::Status::kFound) << trial;
    EXPECT_EQ(full.reduction, CertifiedEdge::Reduction::kNone) << trial;
    EXPECT_NEAR(full.omega / red.omega, 1.0, 1e-7) << trial;
    ExpectVerifiedEdge(plant, g, red, trial, {1.0, 0.999, 0.1});
  }
}

TEST(CertifiedEdge, DecoupledAxesTakeTheSmallestAxisEdge) {
  // B diagonal, each axis its own T and K̄ (the third a copy of the first in odd trials, so
  // one SDP serves both): the edge is the smallest one-axis edge, and the full SDP agrees.
  std::mt19937 rng(1717);
  for (int trial = 0; trial < 4; ++trial) {
    const int n = 3;
    VectorXd b(n), T(n);
    for (int i = 0; i < n; ++i) {
      b[i] = testing::LogUniform(rng, 0.05, 5.0);
      T[i] = testing::LogUniform(rng, 1e-3, 1.0);
    }
    ScaledGains g = testing::RandomScaledGains(rng, n);
    if (trial % 2 == 1) {
      T[2] = T[0];
      for (VectorXd* k : {&g.k1, &g.k2, &g.k3, &g.kp, &g.kd}) (*k)[2] = (*k)[0];
    }
    const Plant plant = MakePlant(MatrixXd(b.asDiagonal()), T);
    const CertifiedEdge red = OptimizedCertifiedEdge(plant, g, 1e6);
    ASSERT_EQ(red.status, CertifiedEdge::Status::kFound) << trial;
    EXPECT_EQ(red.reduction, CertifiedEdge::Reduction::kDecoupledAxes) << trial;
    double smallest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const CertifiedEdge e = OptimizedCertifiedEdge(
          MakePlant(MatrixXd::Constant(1, 1, b[i]), VectorXd::Constant(1, T[i])), AxisOf(g, i),
          1e6);
      ASSERT_EQ(e.status, CertifiedEdge::Status::kFound) << trial << " axis " << i;
      smallest = std::min(smallest, e.omega);
    }
    // Each axis SDP here has its own B (there B = 1): the same edge to the SDP's accuracy.
    EXPECT_NEAR(red.omega / smallest, 1.0, 1e-8) << trial;
    const CertifiedEdge full = OptimizedCertifiedEdge(plant, g, 1e6, 0.0, /*reduce_axes=*/false);
    ASSERT_EQ(full.status, CertifiedEdge::Status::kFound) << trial;
    EXPECT_NEAR(full.omega / red.omega, 1.0, 1e-7) << trial;
    ExpectVerifiedEdge(plant, g, red, trial, {1.0, 0.999, 0.1});
  }
}

TEST(CertifiedEdge, AnIllConditionedLiftFallsBackToTheFullSdp) {
  // B = [1 0.9; 0.9 1] (cond 19) with alike axes: the Jacobi-scaled λ_min of (BBᵀ)⁻¹ is
  // 1 − 1.8/1.81, and the lifted certificate's scale-free margin (about the axis SDP's times
  // that) fails the verification even backed off by 1e-2: the full SDP answers, as without
  // the reduction.
  MatrixXd B(2, 2);
  B << 1.0, 0.9, 0.9, 1.0;
  const Plant plant = MakePlant(B, VectorXd::Constant(2, 0.1));
  const ScaledGains g = BandwidthGains(2, 1.0, 0.1);
  const CertifiedEdge e = OptimizedCertifiedEdge(plant, g, 1e6);
  const CertifiedEdge full = OptimizedCertifiedEdge(plant, g, 1e6, 0.0, /*reduce_axes=*/false);
  ASSERT_EQ(e.status, CertifiedEdge::Status::kFound);
  EXPECT_EQ(e.reduction, CertifiedEdge::Reduction::kNone);
  EXPECT_EQ(e.omega, full.omega);
  // Every n-axis certificate compresses to a one-axis one: the one-axis edge (14.9277609,
  // PaperPlantReferenceValues) bounds it from above.
  EXPECT_LT(e.omega, 14.9277609);
  EXPECT_GT(e.omega, 14.9277609 * (1.0 - 1e-6));
}

TEST(CertifiedEdge, AnEdgeBelowTheSearchedRangeIsNotReported) {
  // κ = 100: ω_c ≈ 1.24e-5 rad/s, below the default range's 1e-4 (the scan reports nothing
  // there either); the edge itself is found and verified.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 100.0);
  const CertifiedEdge e = OptimizedCertifiedEdge(plant, g, 1e6);
  ASSERT_EQ(e.status, CertifiedEdge::Status::kFound);
  EXPECT_LT(e.omega, 1e-4);
  const Edges both = BothEdges(plant, g);
  EXPECT_EQ(both.sdp, 0.0);
  EXPECT_EQ(both.bisection, 0.0);
}

TEST(CertifiedEdge, ScalingReferenceDoesNotChangeTheEdge) {
  // ω0 only scales the SDP: the edge is the same from three references.
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  const double a = OptimizedCertifiedEdge(plant, g, 1e6).omega;
  EXPECT_NEAR(OptimizedCertifiedEdge(plant, g, 1e6, 36.27).omega / a, 1.0, 1e-7);
  EXPECT_NEAR(OptimizedCertifiedEdge(plant, g, 1e6, 1000.0).omega / a, 1.0, 1e-7);
}

TEST(CertifiedEdge, RangeEndAndApplicability) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  // Searched only up to 5 rad/s (below ω_c ≈ 14.93): the set reaches the range end.
  const CertifiedEdge low = OptimizedCertifiedEdge(plant, g, 5.0);
  ASSERT_EQ(low.status, CertifiedEdge::Status::kFound);
  EXPECT_TRUE(low.reaches_range_end);
  EXPECT_NEAR(low.omega, 5.0, 1e-6);
  LogScanOptions scan;
  scan.hi = 5.0;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const IntervalSet set = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  ASSERT_EQ(set.intervals.size(), 1u);
  EXPECT_FALSE(set.intervals[0].hi.has_value());  // open at the range end
  // B0 ≠ B: not applicable, and the set is empty.
  Plant mismatch = plant;
  mismatch.B_model(0, 0) = 1.5;
  EXPECT_EQ(OptimizedCertifiedEdge(mismatch, g, 1e6).status, CertifiedEdge::Status::kNotApplicable);
  EXPECT_TRUE(OptimizedCertificateOmegaIntervals(mismatch, g, exact, scan).empty());
  EXPECT_THROW(OptimizedCertifiedEdge(plant, g, 0.0), std::invalid_argument);
  EXPECT_EQ(ToString(CertifiedEdge::Status::kFound), "found");
}

}  // namespace
}  // namespace adrcert
