// The optimized certificate's ω set from one SDP (analysis/certified_edge.cc) against the
// scan-and-bisection oracle, and the ωT argument it rests on checked by the independent
// verification.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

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
  // Paper plant (MATH.md §9: B = 1, T = 0.1 s, Table 1 gains): the optimized block-diagonal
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
  // eight decades and its unscaled LDLᵀ met a pivot that cancelled to zero (found measuring
  // issue 13); the path then spent its 300-step budget raising t without moving and the end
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
  // the one-SDP edge equals the bisection's to 1e-7 relative (issue 13's requirement).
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
    for (double f : {1.0, 0.999, 0.9, 0.5, 0.1, 1e-2, 1e-4, 1e-6}) {
      ScaledGains at = g;
      at.omega = f * e.omega;
      const double s = f * f * f * f;
      EXPECT_TRUE(VerifyCertificate(plant, at, e.Pc * s, e.Po * s).certified())
          << trial << " at " << f << " omega_c";
    }
    CertificateSearcher searcher(plant, g);
    EXPECT_NE(searcher.Exists(e.omega * (1 + 1e-5)), Feasibility::kCertified) << trial;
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
  // Four coupled axes: the barrier's 300 steps end ~1e-7 inside the edge; the reported end
  // is certified and the existence test finds none 1e-6 above it.
  MatrixXd B(4, 4);
  B << 1.0, 0.2, 0.0, 0.1, 0.2, 1.5, 0.1, 0.0, 0.0, 0.1, 0.8, 0.2, 0.1, 0.0, 0.2, 1.2;
  const Plant plant = MakePlant(B, VectorXd::Constant(4, 0.1));
  const ScaledGains g = BandwidthGains(4, 1.0, 0.1);
  LogScanOptions scan;
  scan.relative_tolerance = 1e-8;
  const IntervalSet exact =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const IntervalSet set = OptimizedCertificateOmegaIntervals(plant, g, exact, scan);
  ASSERT_TRUE(set.sup());
  const CertifiedEdge raw = OptimizedCertifiedEdge(plant, g, scan.hi, *exact.sup());
  ASSERT_EQ(raw.status, CertifiedEdge::Status::kFound);
  EXPECT_GE(*set.sup(), raw.omega);
  CertificateSearcher searcher(plant, g);
  EXPECT_EQ(searcher.Exists(*set.sup()), Feasibility::kCertified);
  EXPECT_NE(searcher.Exists(*set.sup() * (1.0 + 1e-6)), Feasibility::kCertified);
  // The one-axis edge of the same gains (B0 = B: the axes decouple in modal coordinates).
  EXPECT_NEAR(*set.sup() / 14.927760742, 1.0, 1e-7);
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
