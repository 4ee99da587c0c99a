// The robust sets where the ωT scaling decides them: the certified set from one SDP
// and the existence test (analysis/robust_certified_edge.cc) against the scan, the robust
// exact set read off the nominal one (RobustExactFromNominal) against the corner-and-search
// scan, and the scaling identity both rest on.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "adrcert/analysis/robust_certified_edge.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/numerics/positive_definite.h"
#include "test_util.h"

namespace adrcert {
namespace {

// The robust exact ω set as the search finds it, without the covering proof (the tests of
// the search and of the certified edges inside it).
RobustExactOptions SearchOnly() {
  RobustExactOptions o;
  o.prove_sets = false;
  return o;
}

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::LogUniform;
using testing::Uniform;

RobustBox LagBox(const MatrixXd& B, const MatrixXd& B0, const VectorXd& T) {
  const int n = static_cast<int>(B.rows());
  RobustBox b;
  b.B_ref = B;
  b.B_model = B0;
  b.s_lo = b.s_hi = VectorXd::Ones(n);
  b.T_lo = VectorXd::Zero(n);
  b.T_hi = T;
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(n);
  return b;
}

// A slope-free box with T_lo = 0: n = 1 (B_model ≠ B_ref on some) or two decoupled axes,
// an s range on most.
struct Case {
  RobustBox box;
  ScaledGains gains;
};
Case RandomSlopeFreeCase(std::mt19937& rng, int trial) {
  const int n = trial % 3 == 2 ? 2 : 1;
  MatrixXd B = testing::RandomB(rng, n);
  if (n == 2) B = MatrixXd(B.diagonal().asDiagonal());
  MatrixXd B0 = B;
  if (trial % 4 == 1) B0 *= Uniform(rng, 0.85, 1.15);
  VectorXd T(n);
  for (int i = 0; i < n; ++i) T[i] = LogUniform(rng, 1e-3, 1.0);
  Case c{LagBox(B, B0, T), {}};
  const double w = trial % 5 == 0 ? 0.0 : Uniform(rng, 0.0, 0.3);
  c.box.s_common = trial % 2 == 0;
  c.box.s_lo = VectorXd::Constant(n, 1.0 - w);
  c.box.s_hi = VectorXd::Constant(n, 1.0 + w);
  c.gains = trial % 2 ? BandwidthGains(n, 1.0, LogUniform(rng, 0.01, 1.0))
                      : testing::RandomScaledGains(rng, n);
  return c;
}

LogScanOptions ScanFor(const RobustBox& b) {
  LogScanOptions scan;
  scan.lo = 1e-3 / b.T_hi.maxCoeff();
  scan.hi = 1e3 / b.T_hi.maxCoeff();
  scan.points_per_decade = 10;
  return scan;
}

// S(ω) of robust_certified_edge.cc per axis: ξ̂ = Sξ.
VectorXd Weights(int n, double omega) {
  VectorXd w(6 * n);
  const double p[6] = {1.0,         1.0 / omega,           1.0,
                       1.0 / omega, 1.0 / (omega * omega), 1.0 / (omega * omega)};
  for (int a = 0; a < 6; ++a) w.segment(a * n, n).setConstant(p[a]);
  return w;
}

// The identity the one-SDP argument rests on: S A(ω) S⁻¹/ω + ω⁻¹τE does not depend on ω
// (slope-free vertices; B_model ≠ B_ref and coupled B included).
TEST(RobustEdge, LoopIsOmegaTimesAnOmegaFreeMatrixPlusTheLag) {
  std::mt19937 rng(1301);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 2;
    const MatrixXd B = testing::RandomB(rng, n);
    RobustBox box = LagBox(B, B * Uniform(rng, 0.8, 1.2), VectorXd::Constant(n, 0.05));
    const ScaledGains g0 = testing::RandomScaledGains(rng, n);
    RobustPoint p;
    p.s = VectorXd::Constant(n, Uniform(rng, 0.5, 2.0));
    p.tau = VectorXd::Constant(n, LogUniform(rng, 0.1, 100.0));
    p.friction = p.secant = p.slope = VectorXd::Zero(n);
    auto omega_free = [&](double w) {
      ScaledGains g = g0;
      g.omega = w;
      const VectorXd s = Weights(n, w);
      MatrixXd A = s.asDiagonal() * RobustLoopMatrix(box, ToPhysical(g), p) *
                   s.cwiseInverse().asDiagonal() / w;
      for (int i = 0; i < n; ++i) A(5 * n + i, 5 * n + i) += p.tau[i] / w;
      return A;
    };
    const MatrixXd a = omega_free(0.7), b = omega_free(230.0);
    EXPECT_LE((a - b).norm(), 1e-11 * a.norm()) << trial;
  }
}

// Paper plant, default box (T' ∈ [0, 0.1 s]): the robust certified edges of docs/theory.md §11's
// reference figures (24.9, 16.3, 5.29 rad/s; robust_test's ReferenceFigures) equal the scan's
// to its 1e-6 tolerance, with far fewer existence tests.
TEST(RobustEdge, PaperPlantAgreesWithTheScan) {
  const RobustBox box =
      LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const double kappas[] = {0.01, 0.1, 1.0}, cert[] = {24.9, 16.3, 5.29};
  for (int k = 0; k < 3; ++k) {
    const ScaledGains g = BandwidthGains(1, 1.0, kappas[k]);
    LogScanOptions scan;
    const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
    scan.points_per_decade = 10;
    const IntervalSet one = RobustCertifiedOmegaIntervals(box, g, ex, scan);
    const IntervalSet by_scan = RobustCertifiedOmegaIntervalsByScan(box, g, ex, scan);
    ASSERT_TRUE(one.sup() && by_scan.sup()) << kappas[k];
    EXPECT_NEAR(*one.sup() / *by_scan.sup(), 1.0, 3e-6) << kappas[k];
    EXPECT_NEAR(*one.sup(), cert[k], 5e-3 * cert[k]) << kappas[k];
    EXPECT_LT(one.evaluations, by_scan.evaluations / 4) << kappas[k];
    ASSERT_EQ(one.intervals.size(), 1u);
    EXPECT_EQ(one.intervals[0].lo, by_scan.intervals[0].lo);
  }
}

TEST(RobustEdge, AgreesWithTheScanOnRandomBoxes) {
  std::mt19937 rng(1302);
  int compared = 0;
  for (int trial = 0; trial < 18; ++trial) {
    const Case c = RandomSlopeFreeCase(rng, trial);
    ASSERT_TRUE(RobustOneSdpApplies(c.box)) << trial;
    const LogScanOptions scan = ScanFor(c.box);
    const IntervalSet ex = RobustExactOmegaIntervals(c.box, c.gains, scan, SearchOnly());
    const IntervalSet one = RobustCertifiedOmegaIntervals(c.box, c.gains, ex, scan);
    const IntervalSet by_scan = RobustCertifiedOmegaIntervalsByScan(c.box, c.gains, ex, scan);
    ASSERT_EQ(one.empty(), by_scan.empty()) << trial;
    if (one.empty()) continue;
    EXPECT_LT(one.evaluations, by_scan.evaluations) << trial;  // the one-SDP path answered
    ASSERT_EQ(one.sup().has_value(), by_scan.sup().has_value()) << trial;
    if (one.sup()) {
      EXPECT_NEAR(*one.sup() / *by_scan.sup(), 1.0, 5e-6) << trial;
    }
    ++compared;
  }
  EXPECT_GE(compared, 10);
}

// Coupled axes (one lag weight per axis: no single SDP) keep the interval property: the
// bisection with the existence test equals the scan, with fewer tests.
TEST(RobustEdge, CoupledAxesBisectTheInterval) {
  std::mt19937 rng(1305);
  int compared = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const MatrixXd B = testing::RandomB(rng, 2);
    ASSERT_FALSE(LagBox(B, B, VectorXd::Ones(2)).decoupled());
    RobustBox box = LagBox(B, B, VectorXd::Constant(2, LogUniform(rng, 1e-3, 1.0)));
    box.T_hi[1] *= Uniform(rng, 0.5, 2.0);
    if (trial % 2) {
      box.s_lo.setConstant(0.8);
      box.s_hi.setConstant(1.2);
    }
    const ScaledGains g = BandwidthGains(2, 1.0, LogUniform(rng, 0.01, 1.0));
    const LogScanOptions scan = ScanFor(box);
    const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
    const IntervalSet bis = RobustCertifiedOmegaIntervals(box, g, ex, scan);
    const IntervalSet by_scan = RobustCertifiedOmegaIntervalsByScan(box, g, ex, scan);
    ASSERT_EQ(bis.empty(), by_scan.empty()) << trial;
    if (bis.empty()) continue;
    EXPECT_LT(bis.evaluations, by_scan.evaluations) << trial;
    ASSERT_TRUE(bis.sup() && by_scan.sup()) << trial;
    EXPECT_NEAR(*bis.sup() / *by_scan.sup(), 1.0, 5e-6) << trial;
    ++compared;
  }
  EXPECT_GE(compared, 3);
}

// Coupled axes that are alike (one T_hi, one s range, B_model = B_ref, one K̄): the edge is the
// one-axis edge with B = 1 (robust_certified_edge.cc: the lift Tᵀ(p ⊗ (B0B0ᵀ)⁻¹)T and the
// compression to {x ⊗ v}). Against the scan of the n-axis box with its own capped SDP, an
// independent construction; the lifted P checked at the vertices by the loop matrix.
TEST(RobustEdge, AlikeCoupledAxesTakeTheOneAxisEdge) {
  std::mt19937 rng(1306);
  for (int trial = 0; trial < 4; ++trial) {
    const int n = trial == 3 ? 3 : 2;
    MatrixXd B(n, n);
    VectorXd d(n);
    for (int i = 0; i < n; ++i) d[i] = LogUniform(rng, 0.2, 5.0);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        B(i, j) = i == j ? d[i] : Uniform(rng, -0.2, 0.2) * std::sqrt(d[i] * d[j]);
    const double T = LogUniform(rng, 1e-3, 1.0);
    RobustBox box = LagBox(B, B, VectorXd::Constant(n, T));
    if (trial >= 2) {  // a common s range
      box.s_lo.setConstant(0.8);
      box.s_hi.setConstant(1.25);
    }
    ScaledGains g = trial % 2 ? BandwidthGains(n, 1.0, LogUniform(rng, 0.01, 1.0))
                              : testing::RandomScaledGains(rng, 1);
    for (VectorXd* k : {&g.k1, &g.k2, &g.k3, &g.kp, &g.kd}) *k = VectorXd::Constant(n, (*k)[0]);
    std::string why;
    EXPECT_FALSE(RobustOneSdpApplies(box));
    ASSERT_TRUE(RobustOneSdpApplies(box, g, &why)) << trial << ": " << why;
    const LogScanOptions scan = ScanFor(box);
    const RobustEdge e = RobustCertifiedEdge(box, g, scan.hi);
    ASSERT_EQ(e.status, RobustEdge::Status::kFound) << trial;
    EXPECT_TRUE(e.alike_axes) << trial;
    RobustBox one = LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, T));
    one.s_lo.setConstant(box.s_lo[0]);
    one.s_hi.setConstant(box.s_hi[0]);
    ScaledGains g1 = g;
    for (VectorXd* k : {&g1.k1, &g1.k2, &g1.k3, &g1.kp, &g1.kd}) k->conservativeResize(1);
    const RobustEdge e1 = RobustCertifiedEdge(one, g1, scan.hi);
    ASSERT_EQ(e1.status, RobustEdge::Status::kFound) << trial;
    EXPECT_LE(e.omega, e1.omega) << trial;  // e1's end, backed off where the lift needs it
    EXPECT_GT(e.omega, e1.omega * (1.0 - 1e-6)) << trial;
    EXPECT_EQ(e.omega_upper, e1.omega_upper) << trial;
    // The lifted P: ũ-decoupled, and a common V at the box's vertices.
    ScaledGains at = g;
    at.omega = e.omega;
    EXPECT_LE(e.P.bottomLeftCorner(n, 5 * n).norm(), 1e-12 * e.P.norm()) << trial;
    EXPECT_TRUE(CheckPositiveDefinite(e.P).positive_definite) << trial;
    for (double sv : {box.s_lo[0], box.s_hi[0]}) {
      RobustPoint p;
      p.s = VectorXd::Constant(n, sv);
      p.tau = box.T_hi.cwiseInverse();
      p.friction = p.secant = p.slope = VectorXd::Zero(n);
      const MatrixXd A = RobustLoopMatrix(box, ToPhysical(at), p);
      // Jacobi-scaled (the entries span decades), by eigenvalues.
      const MatrixXd L = -(A.transpose() * e.P + e.P * A);
      const VectorXd j = L.diagonal().cwiseSqrt().cwiseInverse();
      const MatrixXd Ls = j.asDiagonal() * L * j.asDiagonal();
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(Ls).eigenvalues().minCoeff(), 1e-10)
          << trial << " s " << sv;
    }
    if (n > 2) continue;  // the n = 3 scan costs seconds
    const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
    const IntervalSet set = RobustCertifiedOmegaIntervals(box, g, ex, scan);
    const IntervalSet by_scan = RobustCertifiedOmegaIntervalsByScan(box, g, ex, scan);
    ASSERT_TRUE(set.sup() && by_scan.sup()) << trial;
    EXPECT_NEAR(*set.sup() / *by_scan.sup(), 1.0, 5e-6) << trial;
  }
}

TEST(RobustEdge, SixAlikeAxesLiftTheEdgeOfALargerMargin) {
  // Six axes, B = I + 0.2(11ᵀ − I) (cond 2.5), T = 0.1 s, κ = 0.01: the lift of the one-axis
  // edge for δ = 1e-10 fails the six-axis margin test (its Jacobi-scaled margin shrinks by μ,
  // the λ_min of the Jacobi-scaled (BBᵀ)⁻¹); the one-axis edge for δ/μ lifts and passes. It
  // lies in the one-axis KYP bracket, which bounds the six-axis edge too.
  const int n = 6;
  const MatrixXd B =
      MatrixXd::Identity(n, n) + 0.2 * (MatrixXd::Ones(n, n) - MatrixXd::Identity(n, n));
  const RobustBox box = LagBox(B, B, VectorXd::Constant(n, 0.1));
  const ScaledGains g = BandwidthGains(n, 1.0, 0.01);
  const RobustEdge e = RobustCertifiedEdge(box, g, 1e6);
  ASSERT_EQ(e.status, RobustEdge::Status::kFound);
  EXPECT_TRUE(e.alike_axes);
  EXPECT_GE(e.margin, kDefaultPositiveDefiniteMargin);
  EXPECT_LE(e.omega, e.omega_upper);
  EXPECT_GT(e.omega, e.omega_upper * (1.0 - 1e-6));
  // The one-axis witness: the default scenario's (robust.certified's KYP bound, 24.879111709).
  EXPECT_NEAR(e.omega_upper, 24.8791117, 1e-6);
}

TEST(RobustEdge, TheSdpKeepsTheRequestedMargin) {
  // Paper plant box (T' ∈ [0, 0.1 s]): the SDP's own margin follows the verification's δ.
  // It was fixed at 1.5× the default 1e-10 and so, from δ = 5e-10 on, its end failed the
  // verification and the edge was undecided (found lifting coupled alike axes, whose lift
  // needs the one-axis edge at δ/μ). The ends stay in the KYP bracket.
  const RobustBox box =
      LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 0.01);
  for (const double margin : {1e-10, 5e-10, 1e-9, 1e-8}) {
    const RobustEdge e = RobustCertifiedEdge(box, g, 1e6, 0.0, margin);
    ASSERT_EQ(e.status, RobustEdge::Status::kFound) << margin;
    EXPECT_GE(e.margin, margin) << margin;
    EXPECT_LE(e.omega, e.omega_upper) << margin;
    EXPECT_GT(e.omega, e.omega_upper * (1.0 - 1e-5)) << margin;
  }
}

TEST(RobustEdge, CoupledAxesThatDifferAreNotReduced) {
  MatrixXd B(2, 2);
  B << 1.0, 0.2, 0.1, 0.8;
  const RobustBox base = LagBox(B, B, VectorXd::Constant(2, 0.1));
  const ScaledGains g = BandwidthGains(2, 1.0, 0.1);
  std::string why;
  EXPECT_TRUE(RobustOneSdpApplies(base, g, &why)) << why;
  EXPECT_TRUE(why.empty()) << why;
  auto Reason = [&](const RobustBox& b, const ScaledGains& gg) {
    std::string r;
    EXPECT_FALSE(RobustOneSdpApplies(b, gg, &r));
    EXPECT_EQ(RobustCertifiedEdge(b, gg, 1e3).status, RobustEdge::Status::kNotApplicable);
    return r;
  };
  RobustBox b = base;
  b.T_hi[1] = 0.2;
  EXPECT_EQ(Reason(b, g), "coupled axes with different T_hi");
  b = base;
  b.s_common = false;
  b.s_lo << 0.9, 0.8;
  b.s_hi << 1.1, 1.2;
  EXPECT_EQ(Reason(b, g), "coupled axes with different B scale ranges");
  b.s_lo << 0.9, 0.9;
  b.s_hi << 1.1, 1.1;
  EXPECT_EQ(Reason(b, g), "coupled axes with independent B scales");
  b = base;
  b.B_model(0, 1) = 0.25;
  EXPECT_EQ(Reason(b, g), "coupled axes with B_model != B");
  ScaledGains other = g;
  other.k3[1] = 0.9;
  EXPECT_EQ(Reason(base, other), "coupled axes with different gains");
  b = base;
  b.T_lo[0] = 0.01;  // the box-only conditions come first
  EXPECT_NE(Reason(b, g).find("axis 0 has T_lo > 0"), std::string::npos);
  EXPECT_THROW(RobustOneSdpApplies(base, BandwidthGains(1, 1.0, 0.1)), std::invalid_argument);
  // A decoupled box applies without the gains' help, and `why` is cleared.
  why = "stale";
  EXPECT_TRUE(RobustOneSdpApplies(
      LagBox(MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), VectorXd::Constant(2, 0.1)), other,
      &why));
  EXPECT_TRUE(why.empty()) << why;
}

// κ = 1e-4 (the end of the valid range), ω from 1e-6. Found while hardening: the SDP ended
// far inside (1.1e-5 rad/s after its 200 steps), the robust exact set splits into slivers
// below 7e-3 rad/s and the capped existence test misses certificates at small ω, so the
// bisection could not start and the scan answered (0, 1.44]. With the exact line search of
// the barrier (numerics/sdp/barrier.cc) the SDP, started from the KYP Riccati solution, now
// stops inside the KYP bracket: its end carries a verified certificate within 1e-6 of the
// witness bound omega_upper (26.3668 rad/s), far above what the scan finds (a sound but
// weak lower bound here); the set stays clipped to the exact set's slivers.
TEST(RobustEdge, AtTheEndOfTheKappaRangeTheEdgeReachesTheKypBracket) {
  const RobustBox box =
      LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 1e-4);
  LogScanOptions scan;
  scan.lo = 1e-6;
  scan.hi = 1e9;
  const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
  ASSERT_TRUE(ex.sup());
  const RobustEdge e = RobustCertifiedEdge(box, g, scan.hi, *ex.sup());
  ASSERT_EQ(e.status, RobustEdge::Status::kFound);
  ASSERT_EQ(e.frequency_axes, 1);
  EXPECT_LE(e.omega, e.omega_upper);
  EXPECT_GE(e.omega, e.omega_upper * (1.0 - 1e-6));
  EXPECT_NEAR(e.omega_upper, 26.3668, 1e-3);
  scan.points_per_decade = 10;
  const IntervalSet got = RobustCertifiedOmegaIntervals(box, g, ex, scan);
  const IntervalSet by_scan = RobustCertifiedOmegaIntervalsByScan(box, g, ex, scan);
  ASSERT_TRUE(got.sup() && by_scan.sup());
  EXPECT_EQ(*got.sup(), e.omega);
  EXPECT_GE(*got.sup(), *by_scan.sup());
  EXPECT_EQ(got.intervals.size(), ex.intervals.size());  // clipped to every sliver
}

// The edge's P, carried to ω = f·ω_c in the ω-free coordinates, passes the independent
// verification at every vertex for f from 1 down to 1e-6 (the interval claim), and no
// certificate exists at ω_c(1 + 1e-4).
TEST(RobustEdge, OneCertificateCoversEverySmallerOmega) {
  std::mt19937 rng(1303);
  int checked = 0;
  for (int trial = 0; trial < 9; ++trial) {
    const Case c = RandomSlopeFreeCase(rng, trial);
    const RobustEdge e = RobustCertifiedEdge(c.box, c.gains, ScanFor(c.box).hi);
    if (e.status != RobustEdge::Status::kFound || e.reaches_range_end) continue;
    const int n = c.box.n();
    const VectorXd s_c = Weights(n, e.omega);
    const MatrixXd Phat = s_c.cwiseInverse().asDiagonal() * e.P * s_c.cwiseInverse().asDiagonal();
    for (double f : {1.0, 0.3, 1e-2, 1e-4, 1e-6}) {
      ScaledGains g = c.gains;
      g.omega = f * e.omega;
      const VectorXd s = Weights(n, g.omega);
      const MatrixXd P = s.asDiagonal() * Phat * s.asDiagonal();
      EXPECT_TRUE(CheckPositiveDefinite(P).positive_definite) << trial << " f " << f;
      for (double sv : {c.box.s_lo[0], c.box.s_hi[0]}) {
        RobustPoint p;
        p.s = VectorXd::Constant(n, sv);
        p.tau = c.box.T_hi.cwiseInverse();
        p.friction = p.secant = p.slope = VectorXd::Zero(n);
        const MatrixXd A = RobustLoopMatrix(c.box, ToPhysical(g), p);
        EXPECT_TRUE(CheckPositiveDefinite(-(A.transpose() * P + P * A)).positive_definite)
            << trial << " f " << f << " s " << sv;
      }
    }
    ScaledGains above = c.gains;
    above.omega = e.omega * (1.0 + 1e-4);
    RobustCertificateOptions o;
    o.maximize_decay = false;
    EXPECT_FALSE(SearchRobustCertificate(c.box, ToPhysical(above), o).certified()) << trial;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

// w_c off (paper plant, T' ∈ [0, 0.1 s], κ = 0.01): the certificate needs cond(P) beyond the
// capped SDP's 1e6, which finds none from ω ≈ 15 on (the earlier scan stopped at 15.43 rad/s);
// the one-SDP edge lies at ≈ 408.8 rad/s. SearchRobustCertificate takes the edge's P below it
// (verified again, with a decay rate), and the edge's P is a true certificate there: checked
// here in long double.
TEST(RobustEdge, CertifyTakesTheEdgeWhereTheCappedSdpFindsNone) {
  RobustBox box = LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  box.w_c = DisturbanceCompensation::kOff;
  const ScaledGains g = BandwidthGains(1, 1.0, 0.01);
  const RobustEdge e = RobustCertifiedEdge(box, g, 1e6);
  ASSERT_EQ(e.status, RobustEdge::Status::kFound);
  EXPECT_NEAR(e.omega, 408.78, 0.05);
  for (double f : {0.05, 0.5, 0.999}) {
    ScaledGains at = g;
    at.omega = f * e.omega;
    const RobustCertificate c = SearchRobustCertificate(box, ToPhysical(at));
    ASSERT_TRUE(c.certified()) << f << ": " << c.note;
    EXPECT_GE(c.decay_rate, 0.0);
    RobustPoint p;
    p.s = VectorXd::Ones(1);
    p.tau = box.T_hi.cwiseInverse();
    p.friction = p.secant = p.slope = VectorXd::Zero(1);
    using ML = Eigen::Matrix<long double, -1, -1>;
    const ML A = RobustLoopMatrix(box, ToPhysical(at), p).cast<long double>();
    const ML P = c.P.cast<long double>();
    const ML M = -(A.transpose() * P + P * A) - 2.0L * c.decay_rate * P;
    const Eigen::Matrix<long double, -1, 1> d = M.diagonal().cwiseSqrt().cwiseInverse();
    const ML Ms = d.asDiagonal() * M * d.asDiagonal();
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<ML>(Ms).eigenvalues().minCoeff(), 1e-10L) << f;
  }
  ScaledGains above = g;
  above.omega = 1.01 * e.omega;
  const RobustCertificate c = SearchRobustCertificate(box, ToPhysical(above));
  EXPECT_EQ(c.status, RobustCertificate::Status::kNotFound) << c.note;
  // The bandwidth set follows: (scan.lo, ω_c], its end the SDP's verified point (the capped
  // existence test cannot close the last gap here): within 1e-4 of the edge found from
  // another reference ω.
  LogScanOptions scan;
  const IntervalSet ex = RobustExactOmegaIntervals(box, g, scan, SearchOnly());
  scan.points_per_decade = 10;
  const IntervalSet rc = RobustCertifiedOmegaIntervals(box, g, ex, scan);
  ASSERT_TRUE(rc.sup());
  EXPECT_NEAR(*rc.sup() / e.omega, 1.0, 2e-4);
}

// One vertex per axis (no s range): λ* from the KYP frequency condition. The verified end and
// the witness bound omega_upper bracket ω_c (to 1e-6 on most: then the bandwidth set needs no
// existence test; else the test closes the gap inside the bracket); the plain SDP's verified
// end (another construction) is never above omega_upper, and the capped existence test finds
// no certificate just above it. Paper plant (κ = 0.01, 0.1, 1; w_c off), random n = 1 (B_model ≠
// B_ref on some) and decoupled n = 2.
TEST(RobustEdge, FrequencyConditionBracketsTheEdge) {
  std::vector<Case> cases;
  const RobustBox paper =
      LagBox(MatrixXd::Ones(1, 1), MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  for (double k : {0.01, 0.1, 1.0}) cases.push_back({paper, BandwidthGains(1, 1.0, k)});
  cases.push_back(cases.front());
  cases.back().box.w_c = DisturbanceCompensation::kOff;
  std::mt19937 rng(1306);
  for (int trial = 0; trial < 10; ++trial) {
    Case c = RandomSlopeFreeCase(rng, trial);
    const double s = Uniform(rng, 0.7, 1.4);
    c.box.s_lo.setConstant(s);
    c.box.s_hi.setConstant(s);
    cases.push_back(c);
  }
  int closed = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const double hi = ScanFor(c.box).hi;
    const RobustEdge e = RobustCertifiedEdge(c.box, c.gains, hi, hi);  // as the set calls it
    ASSERT_EQ(e.status, RobustEdge::Status::kFound) << i;
    EXPECT_EQ(e.frequency_axes, c.box.n()) << i;
    // From the Riccati start (an extreme point) the damped steps crawled: on the paper plant
    // (κ = 0.01, 0.1, 1) 98, 64, 64 steps, the first centering alone 60 of the 98; with the
    // exact line search 45, 39, 40 (89 with w_c off); from the shaped weight (kyp.h) 20, 25, 21.
    EXPECT_LE(e.newton_steps, (i < 3 ? 30 : 100) * c.box.n()) << i;
    if (e.reaches_range_end) continue;
    ASSERT_TRUE(std::isfinite(e.omega_upper)) << i;
    EXPECT_LE(e.omega, e.omega_upper) << i;
    EXPECT_LE(e.omega_upper, e.omega * (1.0 + 1e-5)) << i;
    const RobustEdge sdp = RobustCertifiedEdge(
        c.box, c.gains, hi, 0.0, kDefaultPositiveDefiniteMargin, RobustEdgeMethod::kSdp);
    ASSERT_EQ(sdp.status, RobustEdge::Status::kFound) << i;
    EXPECT_EQ(sdp.frequency_axes, 0) << i;
    EXPECT_LE(sdp.omega, e.omega_upper * (1.0 + 1e-12)) << i;
    EXPECT_GE(sdp.omega, e.omega_upper * (1.0 - 1e-4)) << i;
    ScaledGains above = c.gains;
    above.omega = e.omega_upper * (1.0 + 1e-6);
    RobustCertificateOptions o;
    o.maximize_decay = false;
    EXPECT_FALSE(SearchRobustCertificate(c.box, ToPhysical(above), o).certified()) << i;
    LogScanOptions scan = ScanFor(c.box);
    IntervalSet within;
    within.range_lo = scan.lo;
    within.range_hi = scan.hi;
    within.intervals.push_back(Interval{});  // (0, hi]: everything stable
    within.intervals.back().hi = hi;
    const IntervalSet set = RobustCertifiedOmegaIntervals(c.box, c.gains, within, scan);
    ASSERT_TRUE(set.sup()) << i;
    EXPECT_GE(*set.sup(), e.omega) << i;
    EXPECT_LE(*set.sup(), e.omega_upper) << i;
    if (e.omega_upper <= e.omega * (1.0 + 1e-6)) {  // closed: the edge alone, no existence test
      EXPECT_EQ(*set.sup(), e.omega) << i;
      EXPECT_EQ(set.evaluations, 1) << i;
      ++closed;
    }
  }
  EXPECT_GE(closed, 10);
}

// Nested boxes (RobustBox::nested_in_omega): the robust exact set by bisection equals the
// scan's (s ranges, B_model ≠ B_ref, coupled and decoupled n = 2), with far fewer searches;
// a box with T_lo > 0 is left to the scan (the same evaluations).
TEST(RobustExactByBisection, EqualsTheScanOnNestedBoxes) {
  std::mt19937 rng(1307);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Case c = RandomSlopeFreeCase(rng, trial);
    if (trial % 4 == 3) {  // coupled axes
      c.box.B_ref = testing::RandomB(rng, 2);
      c.box.B_model = c.box.B_ref;
      c.box.s_lo = c.box.s_hi = c.box.T_lo = VectorXd::Zero(2);
      c.box.s_lo.setConstant(0.9);
      c.box.s_hi.setConstant(1.1);
      c.box.T_hi = VectorXd::Constant(2, LogUniform(rng, 1e-3, 1.0));
      c.box.friction_lo = c.box.friction_hi = c.box.compensation_lo = c.box.compensation_hi =
          VectorXd::Zero(2);
      c.gains = BandwidthGains(2, 1.0, LogUniform(rng, 0.01, 1.0));
    }
    ASSERT_TRUE(c.box.nested_in_omega()) << trial;
    LogScanOptions scan = ScanFor(c.box);
    scan.points_per_decade = 40;  // the default density
    const IntervalSet bis = RobustExactOmegaIntervals(c.box, c.gains, scan, SearchOnly());
    const IntervalSet by_scan = RobustExactOmegaIntervalsByScan(c.box, c.gains, scan, SearchOnly());
    ASSERT_EQ(bis.intervals.size(), by_scan.intervals.size()) << trial;
    if (bis.empty()) continue;
    ASSERT_EQ(bis.intervals.size(), 1u) << trial;
    EXPECT_EQ(bis.intervals[0].lo, by_scan.intervals[0].lo) << trial;
    ASSERT_EQ(bis.sup().has_value(), by_scan.sup().has_value()) << trial;
    if (bis.sup()) {
      EXPECT_NEAR(*bis.sup() / *by_scan.sup(), 1.0, 1e-9) << trial;
    }
    EXPECT_LT(4 * bis.evaluations, by_scan.evaluations) << trial;
    ++compared;
  }
  EXPECT_GE(compared, 8);
  Case c = RandomSlopeFreeCase(rng, 0);
  c.box.T_lo[0] = 0.5 * c.box.T_hi[0];
  ASSERT_FALSE(c.box.nested_in_omega());
  const LogScanOptions scan = ScanFor(c.box);
  EXPECT_EQ(RobustExactOmegaIntervals(c.box, c.gains, scan, SearchOnly()).evaluations,
            RobustExactOmegaIntervalsByScan(c.box, c.gains, scan, SearchOnly()).evaluations);
}

TEST(RobustEdge, AppliesOnlyWhereTheScalingHolds) {
  const RobustBox base =
      LagBox(MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2), VectorXd::Constant(2, 0.1));
  std::string why;
  EXPECT_TRUE(RobustOneSdpApplies(base, &why)) << why;
  RobustBox b = base;
  b.B_ref(0, 1) = 0.2;
  EXPECT_FALSE(RobustOneSdpApplies(b, &why));
  EXPECT_NE(why.find("coupled"), std::string::npos) << why;
  b = base;
  b.T_lo[1] = 0.05;
  EXPECT_FALSE(RobustOneSdpApplies(b, &why));
  EXPECT_NE(why.find("axis 1 has T_lo > 0"), std::string::npos) << why;
  b = base;
  b.friction_hi[0] = 0.3;
  EXPECT_FALSE(RobustOneSdpApplies(b, &why));
  EXPECT_NE(why.find("axis 0 has a friction or compensation slope"), std::string::npos) << why;
  const ScaledGains g = BandwidthGains(2, 1.0, 0.1);
  EXPECT_EQ(RobustCertifiedEdge(b, g, 1e3).status, RobustEdge::Status::kNotApplicable);
  EXPECT_THROW(RobustCertifiedEdge(base, g, -1.0), std::invalid_argument);
  b = base;
  b.T_lo.resize(1);  // sizes checked before any entry is read
  EXPECT_THROW(RobustOneSdpApplies(b), std::invalid_argument);
  EXPECT_THROW(RobustCertifiedOmegaIntervals(b, g, IntervalSet{}, LogScanOptions{}),
               std::invalid_argument);
  EXPECT_THROW(RobustCertifiedEdge(base, BandwidthGains(1, 1.0, 0.1), 1e3), std::invalid_argument);
}

// The robust exact set of the default box read off the nominal set equals the corner-and-
// search scan (n = 1 with B_model ≠ B, decoupled n = 2), and is refused wherever the box
// is more than the nominal lag range.
TEST(RobustExactFromNominal, EqualsTheSearchedSet) {
  std::mt19937 rng(1304);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 2;
    Plant plant = testing::RandomPlant(rng, n);
    if (n == 2) plant = MakePlant(MatrixXd(plant.B.diagonal().asDiagonal()), plant.T);
    if (trial % 3 == 1) plant.B_model = plant.B * Uniform(rng, 0.85, 1.15);
    const ScaledGains g = trial % 2 ? BandwidthGains(n, 1.0, LogUniform(rng, 0.01, 1.0))
                                    : testing::RandomScaledGains(rng, n);
    const RobustBox box = LagBox(plant.B, plant.B_model, plant.T);
    LogScanOptions scan = ScanFor(box);
    scan.points_per_decade = 20;
    const IntervalSet nominal =
        StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
    const auto derived =
        RobustExactFromNominal(box, plant, DisturbanceCompensation::kObserver, nominal, scan);
    if (nominal.empty() || nominal.intervals.front().lo != 0.0) {
      EXPECT_FALSE(derived.has_value()) << trial;
      continue;
    }
    ASSERT_TRUE(derived.has_value()) << trial;
    const IntervalSet searched = RobustExactOmegaIntervals(box, g, scan);
    ASSERT_FALSE(searched.empty()) << trial;
    ASSERT_EQ(derived->intervals.size(), 1u);
    EXPECT_EQ(derived->intervals[0].lo, searched.intervals[0].lo) << trial;
    ASSERT_EQ(derived->sup().has_value(), searched.sup().has_value()) << trial;
    if (derived->sup()) {
      // The searched set's end is proved (covering) a bracket below the edge, or is the
      // search's own end where the proof stops short.
      const Interval& top = searched.intervals.back();
      EXPECT_LE(*searched.sup(), *derived->sup() * (1.0 + 1e-8)) << trial;
      EXPECT_NEAR(*searched.sup() / *derived->sup(), 1.0, 1e-8 + 1.01 * top.bracket) << trial;
    }
    ++compared;
  }
  EXPECT_GE(compared, 8);

  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const ScaledGains g = BandwidthGains(1, 1.0, 0.1);
  const LogScanOptions scan;
  const IntervalSet nominal =
      StableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, scan);
  const RobustBox box = LagBox(plant.B, plant.B_model, plant.T);
  EXPECT_TRUE(
      RobustExactFromNominal(box, plant, DisturbanceCompensation::kObserver, nominal, scan));
  auto refused = [&](const RobustBox& b, DisturbanceCompensation wc) {
    return !RobustExactFromNominal(b, plant, wc, nominal, scan).has_value();
  };
  RobustBox b = box;
  b.s_hi[0] = 1.2;
  EXPECT_TRUE(refused(b, DisturbanceCompensation::kObserver));
  b = box;
  b.T_lo[0] = 0.05;
  EXPECT_TRUE(refused(b, DisturbanceCompensation::kObserver));
  b = box;
  b.T_hi[0] = 0.2;
  EXPECT_TRUE(refused(b, DisturbanceCompensation::kObserver));
  b = box;
  b.friction_hi[0] = 1.0;
  EXPECT_TRUE(refused(b, DisturbanceCompensation::kObserver));
  EXPECT_TRUE(refused(box, DisturbanceCompensation::kOff));
}

}  // namespace
}  // namespace adrcert
