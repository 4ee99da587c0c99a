// Coupled axes that split in modal coordinates (docs/theory.md §11, "modal axes"; ModalBox in
// robust_loop.h): B_model = B, one s, no slope and the same gains on every axis make the loop
// at every point of the box similar, by one S = blkdiag(B0⁻¹ ×5, I), to the decoupled loop of
// B0 = I. The tests check the identity itself, the conditions, and the answers built on it
// against the independent 50-digit Routh decision (routh50.h) on the coupled loop's own
// matrix, for 2 to 8 axes.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/certified_edge.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/robust_certificate.h"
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

// The default box of a plant: B as given, every lag in [0, T] (independently per axis).
RobustBox LagBox(const Plant& p) {
  RobustBox b;
  b.B_ref = p.B;
  b.B_model = p.B_model;
  b.s_lo = b.s_hi = VectorXd::Ones(p.n());
  b.T_lo = VectorXd::Zero(p.n());
  b.T_hi = p.T;
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(p.n());
  return b;
}

// Random coupled B = M⁻¹ (M symmetric positive definite, an inertia), distinct lags.
Plant CoupledPlant(std::mt19937& rng, int n) {
  MatrixXd A(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) A(i, j) = Uniform(rng, -1.0, 1.0);
  const MatrixXd M = A * A.transpose() / n + MatrixXd::Identity(n, n);
  VectorXd T(n);
  for (int i = 0; i < n; ++i) T[i] = LogUniform(rng, 0.01, 0.2);
  return MakePlant(M.inverse(), T);
}

// Gains alike on every axis: one random Hurwitz K̄ copied to all axes.
ScaledGains AlikeGains(std::mt19937& rng, int n) {
  const ScaledGains one = testing::RandomScaledGains(rng, 1);
  ScaledGains g = one;
  for (VectorXd* k : {&g.k1, &g.k2, &g.k3, &g.kp, &g.kd}) *k = VectorXd::Constant(n, (*k)[0]);
  return g;
}

RobustPoint PointAt(int n, double s, const VectorXd& T) {
  RobustPoint th;
  th.s = VectorXd::Constant(n, s);
  th.tau = T.cwiseInverse();
  th.friction = th.secant = th.slope = VectorXd::Zero(n);
  return th;
}

// A = S⁻¹ÃS at random points: ‖SA − ÃS‖ at the level of the rounding of the products.
TEST(ModalAxes, TheCoupledLoopIsSimilarToTheDecoupledOne) {
  std::mt19937 rng(3601);
  int checked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 7;
    const Plant p = CoupledPlant(rng, n);
    const PhysicalGains g = ToPhysical(AlikeGains(rng, n));
    RobustBox box = LagBox(p);
    box.s_lo.setConstant(0.8);
    box.s_hi.setConstant(1.25);
    box.w_c = trial % 2 ? DisturbanceCompensation::kObserver : DisturbanceCompensation::kOff;
    const std::optional<RobustBox> modal = ModalBox(box, g);
    ASSERT_TRUE(modal.has_value()) << "trial " << trial;
    EXPECT_TRUE(modal->decoupled());
    const MatrixXd X = p.B.inverse();
    MatrixXd S = MatrixXd::Identity(6 * n, 6 * n);
    for (int c = 0; c < 5; ++c) S.block(c * n, c * n, n, n) = X;
    VectorXd T(n);
    for (int i = 0; i < n; ++i) T[i] = Uniform(rng, 0.01, 1.0) * p.T[i];
    const RobustPoint th = PointAt(n, Uniform(rng, 0.8, 1.25), T);
    const MatrixXd A = RobustLoopMatrix(box, g, th);
    const MatrixXd At = RobustLoopMatrix(*modal, g, th);
    const double scale = (A.norm() * S.norm() + At.norm() * S.norm());
    EXPECT_LE((S * A - At * S).norm(), 1e-12 * scale) << "trial " << trial << ", n = " << n;
    ++checked;
  }
  EXPECT_GE(checked, 40);
}

TEST(ModalAxes, SplitsOnlyWhenTheLawCancelsBAndTheAxesAreAlike) {
  std::mt19937 rng(3602);
  const Plant p = CoupledPlant(rng, 3);
  const ScaledGains g = AlikeGains(rng, 3);
  const RobustBox box = LagBox(p);
  EXPECT_TRUE(ModalBox(box, g).has_value());
  EXPECT_TRUE(ModalBox(box, ToPhysical(g)).has_value());
  {
    ScaledGains h = g;
    h.k1[2] *= 1.01;  // one axis with other gains
    EXPECT_FALSE(ModalBox(box, h).has_value());
    EXPECT_FALSE(ModalBox(box, ToPhysical(h)).has_value());
  }
  {
    RobustBox b = box;
    b.B_model(0, 1) *= 1.0 + 1e-12;  // the law does not cancel B exactly
    EXPECT_FALSE(ModalBox(b, g).has_value());
  }
  {
    RobustBox b = box;  // independent gain scales: diag(s)·B0 does not commute with B0⁻¹
    b.s_common = false;
    b.s_lo.setConstant(0.8);
    b.s_hi.setConstant(1.2);
    EXPECT_FALSE(ModalBox(b, g).has_value());
    b.s_common = true;  // one common s does
    EXPECT_TRUE(ModalBox(b, g).has_value());
  }
  {
    RobustBox b = box;
    b.friction_hi[1] = 50.0;  // a friction slope: B0⁻¹ΔB0 is not diagonal
    EXPECT_FALSE(ModalBox(b, g).has_value());
  }
  {
    RobustBox b = box;  // already decoupled: nothing to do
    b.B_ref = b.B_model = MatrixXd(p.B.diagonal().asDiagonal());
    EXPECT_FALSE(ModalBox(b, g).has_value());
  }
}

// The 50-digit campaign for 5 to 8 coupled axes (and 2 to 4): the nominal exact set's ends and
// the robust exact set, proved through the modal split, against the Routh decision of the
// coupled loop's own matrix — stable inside (the lags at the corners and at random points of
// the n-dimensional lag box), unstable at the proved-unstable point past the end.
TEST(ModalAxes, ProvedSetsOfTwoToEightCoupledAxesHoldAtFiftyDigits) {
  std::mt19937 rng(3603);
  int sets = 0, inside = 0, outside = 0, wrong = 0, undecided = 0;
  for (int trial = 0; trial < 14; ++trial) {
    const int n = 2 + trial % 7;
    const Plant p = CoupledPlant(rng, n);
    ScaledGains sg = BandwidthGains(n, 1.0, LogUniform(rng, 0.02, 0.5));
    const RobustBox box = LagBox(p);
    LogScanOptions scan;
    scan.lo = 1e-2 / p.T.maxCoeff();
    scan.hi = 1e3 / p.T.minCoeff();
    const IntervalSet nominal = StableOmegaIntervals(p, sg, DisturbanceCompensation::kObserver,
                                                     scan);
    const std::optional<IntervalSet> by_scaling = RobustExactFromNominal(
        box, p, DisturbanceCompensation::kObserver, nominal, scan, &sg);
    ASSERT_TRUE(by_scaling.has_value()) << "trial " << trial;
    ASSERT_FALSE(by_scaling->empty()) << "trial " << trial;
    const IntervalSet covered = RobustExactOmegaIntervals(box, sg, scan);
    ++sets;
    for (const IntervalSet* set : {&*by_scaling, &covered}) {
      const Interval& iv = set->intervals.front();
      ASSERT_TRUE(iv.hi.has_value()) << "trial " << trial;
      if (set == &covered && iv.interior != kInteriorByCovering) {
        ++undecided;
        continue;
      }
      for (int k = 0; k <= 4; ++k) {
        sg.omega = std::max(iv.lo, scan.lo) * std::pow(*iv.hi / std::max(iv.lo, scan.lo), k / 4.0);
        const PhysicalGains g = ToPhysical(sg);
        for (int j = 0; j < 6; ++j) {  // corners T_i ∈ {T/1000, T} and random lags
          VectorXd T(n);
          for (int i = 0; i < n; ++i)
            T[i] = j < 2 ? (((i + j) % 2) ? p.T[i] : 1e-3 * p.T[i]) : Uniform(rng, 1e-3, 1.0) * p.T[i];
          if (j == 0) T = p.T;
          const Routh r = testing::Decide50(RobustLoopMatrix(box, g, PointAt(n, 1.0, T)));
          if (r == Routh::kUnstable) {
            ++wrong;
            ADD_FAILURE() << "trial " << trial << " (n = " << n << "): omega " << sg.omega
                          << " called robustly stable, unstable at 50 digits";
          }
          inside += r == Routh::kStable;
        }
      }
      if (iv.hi_outside) {  // the nominal loop at the proved-unstable point past the end
        sg.omega = *iv.hi_outside;
        const Routh r =
            testing::Decide50(RobustLoopMatrix(box, ToPhysical(sg), PointAt(n, 1.0, p.T)));
        EXPECT_EQ(r, Routh::kUnstable) << "trial " << trial << " (n = " << n << ")";
        wrong += r == Routh::kStable;
        outside += r == Routh::kUnstable;
      }
    }
  }
  std::printf("[modal axes, n = 2..8] %d boxes: %d points stable inside, %d unstable past the "
              "end at 50 digits, %d covered sets not proved, %d wrong\n",
              sets, inside, outside, undecided, wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GE(sets, 14);
  EXPECT_GE(inside, 14 * 2 * 5 * 6 * 9 / 10);
  EXPECT_GE(outside, 14);
}

// certify's common V on coupled modal axes: certified, carried back to the loop's coordinates
// and verified there; checked again here on the coupled loop's vertex matrices (P ≻ 0 and the
// decrease at the verified rate, by symmetric eigenvalues), for 2 to 6 axes. The bandwidth
// set and the point answer agree: the gains at ω inside the certified set are certified, and
// the set is that of the decoupled box.
TEST(ModalAxes, TheCommonVIsCarriedBackAndHoldsOnTheCoupledLoop) {
  std::mt19937 rng(3604);
  int certified = 0;
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 5;
    const Plant p = CoupledPlant(rng, n);
    ScaledGains sg = BandwidthGains(n, 1.0, LogUniform(rng, 0.02, 0.5));
    const RobustBox box = LagBox(p);
    const std::optional<RobustBox> modal = ModalBox(box, sg);
    ASSERT_TRUE(modal.has_value());
    LogScanOptions scan;
    scan.lo = 1e-2 / p.T.maxCoeff();
    scan.hi = 1e3 / p.T.minCoeff();
    IntervalSet within;
    within.range_lo = scan.lo;
    within.range_hi = scan.hi;
    within.intervals.push_back(Interval{});
    within.intervals.back().lo = scan.lo;
    within.intervals.back().lo_at_range_start = true;
    const IntervalSet set = RobustCertifiedOmegaIntervals(box, sg, within, scan);
    const IntervalSet direct = RobustCertifiedOmegaIntervals(*modal, sg, within, scan);
    ASSERT_FALSE(set.empty()) << "trial " << trial;
    ASSERT_EQ(set.intervals.front().hi.has_value(), direct.intervals.front().hi.has_value());
    EXPECT_EQ(*set.intervals.front().hi, *direct.intervals.front().hi) << "trial " << trial;
    sg.omega = 0.5 * *set.intervals.front().hi;
    const PhysicalGains g = ToPhysical(sg);
    const RobustCertificate c = SearchRobustCertificate(box, g);
    ASSERT_TRUE(c.certified()) << "trial " << trial << ": " << c.note;
    EXPECT_TRUE(c.modal_axes);
    if (c.P_modal) continue;
    ASSERT_EQ(c.P.rows(), 6 * n);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(c.P).eigenvalues().minCoeff(), 0.0);
    for (const RobustVertex& v : c.vertices) {
      ASSERT_EQ(v.axis, -1);
      const MatrixXd A = RobustLoopMatrix(box, g, v.point);
      const MatrixXd D = -(A.transpose() * c.P + c.P * A) - 2.0 * c.decay_rate * c.P;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (D + D.transpose()))
                    .eigenvalues()
                    .minCoeff(),
                0.0)
          << "trial " << trial;
    }
    ++certified;
  }
  EXPECT_GE(certified, 8);
}

// certify's block-diagonal certificate beyond 4 coupled modal axes: the one-axis certificates
// of the distinct lags lifted by S (certificate_search.cc, SearchModalAxes). It verifies on the
// coupled loop (checked here again by the symmetric eigenvalues of −(PA_s + A_sᵀP) and P), and
// its margin is the worst axis's: no block-diagonal certificate of the coupled loop does
// better (compression to one modal axis), which the whole search at n = 5 confirms.
TEST(ModalAxes, TheBlockDiagonalCertificateIsTheWorstAxisLifted) {
  std::mt19937 rng(3605);
  int checked = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const int n = 5 + trial;
    const Plant p = CoupledPlant(rng, n);
    ScaledGains g = BandwidthGains(n, 1.0, LogUniform(rng, 0.02, 0.3));
    g.omega = LogUniform(rng, 0.05, 0.5) / p.T.maxCoeff();
    const OptimizedCertificate c = SearchCertificate(p, g);
    if (!c.certified()) {
      ADD_FAILURE() << "trial " << trial << ": " << ToString(c.status) << ", " << c.solver_note;
      continue;
    }
    EXPECT_NE(c.solver_note.find("modal"), std::string::npos) << c.solver_note;
    const MatrixXd P = testing::BlockP(c.Pc, c.Po, 1.0);
    const MatrixXd A = ScaledErrorDynamicsMatrix(p, g);
    const MatrixXd Q = -(P * A + A.transpose() * P) / g.omega;
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (Q + Q.transpose()))
                  .eigenvalues()
                  .minCoeff(),
              0.0);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
    double worst = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const OptimizedCertificate one = SearchCertificate(
          MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, p.T[i])), BandwidthGains(1, g.omega, g.kappa));
      ASSERT_TRUE(one.certified());
      worst = std::min(worst, one.margin);
    }
    EXPECT_NEAR(c.margin, worst, 1e-6 * worst) << "trial " << trial;
    if (n == 5) {  // the whole search: no better margin
      CertificateSearcher whole(p, g);
      const OptimizedCertificate w = whole.Optimize(g.omega);
      ASSERT_TRUE(w.certified()) << w.solver_note;
      EXPECT_LE(w.margin, c.margin * (1.0 + 1e-4)) << "trial " << trial;
    }
    ++checked;
  }
  EXPECT_GE(checked, 3);
}

// The optimized certificate's edge beyond 8 coupled modal axes: one SDP per distinct lag with
// B = 1, the smallest edge lifted by S (certified_edge.cc, kModalAxes). The lifted certificate
// is checked again on the coupled loop's own matrix (symmetric eigenvalues); the whole 9-axis
// SDP (reduce_axes = false, 1062 unknowns) ends at or below it, and the whole 9-axis existence
// test (phase one of the block-diagonal search) finds no certificate 1e-4 above it — an
// independent upper bracket.
TEST(ModalAxes, TheEdgeBeyondEightAxesIsTheSmallestLagsEdge) {
  std::mt19937 rng(3609);
  const int n = 9;
  const Plant p = CoupledPlant(rng, n);
  ScaledGains g = BandwidthGains(n, 1.0, 0.05);
  const CertifiedEdge e = OptimizedCertifiedEdge(p, g, 1e6);
  ASSERT_EQ(e.status, CertifiedEdge::Status::kFound);
  EXPECT_EQ(e.reduction, CertifiedEdge::Reduction::kModalAxes);
  EXPECT_TRUE(e.converged);
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const CertifiedEdge one =
        OptimizedCertifiedEdge(MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, p.T[i])),
                               BandwidthGains(1, 1.0, 0.05), 1e6);
    ASSERT_EQ(one.status, CertifiedEdge::Status::kFound);
    smallest = std::min(smallest, one.omega);
  }
  EXPECT_NEAR(e.omega, smallest, 1e-6 * smallest);
  g.omega = e.omega;
  const MatrixXd P = testing::BlockP(e.Pc, e.Po, 1.0);
  const MatrixXd A = ScaledErrorDynamicsMatrix(p, g);
  const MatrixXd Q = -(P * A + A.transpose() * P) / g.omega;
  EXPECT_GT(
      Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (Q + Q.transpose())).eigenvalues().minCoeff(),
      0.0);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatrixXd>(P).eigenvalues().minCoeff(), 0.0);
  const CertifiedEdge whole = OptimizedCertifiedEdge(p, g, 1e6, 0.0, /*reduce_axes=*/false);
  ASSERT_EQ(whole.status, CertifiedEdge::Status::kFound);
  EXPECT_LE(whole.omega, e.omega * (1.0 + 1e-6));
  CertificateSearchOptions whole_only;
  whole_only.reduce_axes = false;  // the whole phase one, not the per-axis test
  CertificateSearcher searcher(p, g, whole_only);
  EXPECT_NE(searcher.Exists(e.omega * (1.0 + 1e-4)), Verdict::kProved);
  std::printf("[modal edge] n = 9: %.10g rad/s (the whole SDP's end %.10g, converged %d)\n",
              e.omega, whole.omega, whole.converged ? 1 : 0);
}

// The existence test of coupled modal axes beyond 4 (per distinct lag, the lift verified on
// the loop) against the whole phase one (reduce_axes = false) and the optimized set's edge
// (the full SDP up to 8 axes): at 12 points from 0.3·ω_c to 1.5·ω_c the two tests agree
// wherever both decide, the per-axis test proves every point ≤ ω_c(1 − 1e-3) and refutes
// every point ≥ ω_c(1 + 1e-3).
TEST(ModalAxes, TheExistenceTestPerAxisAgreesWithTheWholeOne) {
  std::mt19937 rng(3611);
  int compared = 0, per_axis_decided = 0;
  for (int n : {5, 6, 7}) {
    const Plant p = CoupledPlant(rng, n);
    const ScaledGains g = AlikeGains(rng, n);
    const CertifiedEdge e = OptimizedCertifiedEdge(p, g, 1e6);
    ASSERT_EQ(e.status, CertifiedEdge::Status::kFound) << "n " << n;
    CertificateSearchOptions whole_only;
    whole_only.reduce_axes = false;
    CertificateSearcher per_axis(p, g), whole(p, g, whole_only);
    for (int k = 0; k < 12; ++k) {
      const double w = e.omega * 0.3 * std::pow(5.0, k / 11.0);
      const Verdict a = per_axis.Exists(w), b = whole.Exists(w);
      if (a != Verdict::kUndecided && b != Verdict::kUndecided) {
        EXPECT_EQ(a, b) << "n " << n << ", omega " << w << " (edge " << e.omega << ")";
        ++compared;
      }
      if (w <= e.omega * (1.0 - 1e-3)) {
        EXPECT_EQ(a, Verdict::kProved) << "n " << n << ", " << w;
      }
      if (w >= e.omega * (1.0 + 1e-3)) {
        EXPECT_EQ(a, Verdict::kRefuted) << "n " << n << ", " << w;
      }
      per_axis_decided += a != Verdict::kUndecided;
    }
  }
  std::printf("[modal existence] %d points compared with the whole phase one\n", compared);
  EXPECT_GE(compared, 30);
  EXPECT_EQ(per_axis_decided, 36);
}

// The per-axis search under a budget (CertificateSearchOptions::stop): cut at polls spread over
// a full search, a certificate reported verifies on the coupled loop, and a search cut before
// it found one says the time limit stopped it — never that an axis has none.
TEST(ModalAxes, ACutPerAxisSearchClaimsNoAbsence) {
  std::mt19937 rng(3611);
  const int n = 5;
  const Plant p = CoupledPlant(rng, n);
  ScaledGains g = BandwidthGains(n, 1.0, 0.05);
  // Near the certified edge, where the search's start does not certify.
  g.omega = 0.97 * OptimizedCertifiedEdge(
                       MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, p.T.maxCoeff())),
                       BandwidthGains(1, 1.0, 0.05), 1e6)
                       .omega;
  int total = 0;
  CertificateSearchOptions counting;
  counting.stop = [&] { return ++total < 0; };
  const OptimizedCertificate full = SearchCertificate(p, g, counting);
  ASSERT_TRUE(full.certified()) << full.solver_note;
  ASSERT_NE(full.solver_note.find("modal"), std::string::npos);
  int cut = 0, kept = 0;
  for (int j = 0; j < 40; ++j) {
    const int k = total * j / 40;
    int polls = 0;
    CertificateSearchOptions o;
    o.stop = [&] { return polls++ >= k; };
    const OptimizedCertificate c = SearchCertificate(p, g, o);
    if (c.certified()) {
      ++kept;
      EXPECT_TRUE(VerifyCertificate(p, g, c.Pc, c.Po).certified()) << k;
      EXPECT_LE(c.margin, full.margin * (1.0 + 1e-9)) << k;
    } else {
      ++cut;
      EXPECT_EQ(c.solver_note, "stopped at the time limit") << k;
    }
  }
  std::printf("[modal search cut] %d of 40 cuts without a certificate, %d with one (%d polls)\n",
              cut, kept, total);
  EXPECT_GE(cut, 1);
}

}  // namespace
}  // namespace adrcert
