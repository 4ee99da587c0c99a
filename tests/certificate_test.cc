#include "adrcert/analysis/certificate.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/paper_certificate.h"
#include "numerics/damped_newton.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

TEST(Certificate, CompositePMatchesEntrywiseAssembly) {
  std::mt19937 rng(11);
  for (int n = 1; n <= 3; ++n) {
    const MatrixXd Pc = MatrixXd::Random(2 * n, 2 * n), Po = MatrixXd::Random(3 * n, 3 * n);
    const double gamma = testing::LogUniform(rng, 1e-3, 1e3);
    EXPECT_EQ(CompositeP(Pc, Po, gamma), testing::BlockP(Pc, Po, gamma)) << n;
  }
}

TEST(Certificate, DecreaseMatrixIsQY1OfTheBlockFormula) {
  // The identity of docs/theory.md §6, Q_Y1 = −(P A_s + A_sᵀ P)/ω with P = diag(P̄c, P̄o, I), for
  // arbitrary symmetric P̄c, P̄o: the block formula and the product agree to round-off.
  std::mt19937 rng(12);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 3;
    const Plant plant = MakePlant(testing::RandomB(rng, n),
                                  VectorXd::Constant(n, testing::LogUniform(rng, 1e-3, 1.0)));
    ScaledGains g = BandwidthGains(n, testing::LogUniform(rng, 0.1, 100.0),
                                   testing::LogUniform(rng, 0.01, 2.0));
    MatrixXd Pc = MatrixXd::Random(2 * n, 2 * n), Po = MatrixXd::Random(3 * n, 3 * n);
    Pc = (Pc + Pc.transpose()).eval();
    Po = (Po + Po.transpose()).eval();
    const MatrixXd a = QY1Matrix(plant, g, Pc, Po);
    const MatrixXd b =
        LyapunovDecreaseMatrix(CompositeP(Pc, Po), ScaledErrorDynamicsMatrix(plant, g), g.omega);
    EXPECT_LE((a - b).norm(), 1e-10 * a.norm()) << trial;
  }
}

TEST(Certificate, VerifyAcceptsFoundCertificatesAndRejectsTheRest) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  ScaledGains g = BandwidthGains(1, 10.0, 0.01);
  const OptimizedCertificate oc = SearchCertificate(plant, g);
  ASSERT_TRUE(oc.certified());
  const CertificateVerification v = VerifyCertificate(plant, g, oc.Pc, oc.Po, true);
  EXPECT_TRUE(v.certified()) << ToString(v.status);
  EXPECT_TRUE(v.independent_positive_definite);
  EXPECT_LE(v.identity_mismatch, 1e-10);
  EXPECT_GT(v.check.scaled_lambda_min, 0.0);
  // The paper's Q̄ = I certificate certifies nothing on this plant (docs/theory.md §7).
  const ScaledLyapunovPair lp = SolveScaledLyapunov(g, IdentityWeights(1));
  const CertificateVerification w = VerifyCertificate(plant, g, lp.Pc, lp.Po);
  EXPECT_EQ(w.status, CertificateVerification::Status::kNotPositiveDefinite);
  EXPECT_FALSE(w.certified());
  // The same P̄c, P̄o far beyond the exact ω_max (336 rad/s): no certificate.
  g.omega = 1e4;
  EXPECT_FALSE(VerifyCertificate(plant, g, oc.Pc, oc.Po).certified());
  EXPECT_EQ(ToString(CertificateVerification::Status::kConstructionsDisagree),
            "constructions_disagree");
}

TEST(Certificate, ExistsSaysInfeasibleBeyondTheExactSetAndCertifiedInside) {
  const Plant plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  CertificateSearcher s(plant, BandwidthGains(1, 1.0, 0.01));
  EXPECT_EQ(s.Exists(10.0), Verdict::kProved);
  // ω = 1000 > ω_max = 336.13 (exact_stability_test.cc): A_s is not Hurwitz, so no
  // certificate exists and phase one must prove it rather than give up.
  EXPECT_EQ(s.Exists(1000.0), Verdict::kRefuted);
  EXPECT_EQ(ToString(Verdict::kUndecided), "undecided");
}

// φ(x) = Σ log x_i + log(1 − Σ x_i), empty outside the open simplex.
std::optional<double> SimplexLogBarrier(const VectorXd& x) {
  const double rest = 1.0 - x.sum();
  if ((x.array() <= 0.0).any() || !(rest > 0.0)) return std::nullopt;
  return x.array().log().sum() + std::log(rest);
}

TEST(DampedNewton, MaximizesALogBarrier) {
  // φ(x) = Σ log x_i + log(1 − Σ x_i): maximizer x_i = 1/(d + 1) (analytic center of the
  // simplex), reached from any interior point.
  const int d = 3;
  const auto phi = SimplexLogBarrier;
  VectorXd x = VectorXd::Constant(d, 0.01);
  x[0] = 0.9;
  NewtonStep step;
  int it = 0;
  for (; it < 100; ++it) {
    const double rest = 1.0 - x.sum();
    const VectorXd g = x.cwiseInverse() - VectorXd::Constant(d, 1.0 / rest);
    const MatrixXd H = MatrixXd(x.array().square().inverse().matrix().asDiagonal()) +
                       MatrixXd::Constant(d, d, 1.0 / (rest * rest));
    step = DampedNewtonStep(x, *phi(x), g, H, phi);
    if (step.status != NewtonStep::Status::kMoved) break;
  }
  EXPECT_EQ(step.status, NewtonStep::Status::kStationary) << ToString(step.status);
  EXPECT_LT(it, 40);
  for (int i = 0; i < d; ++i) EXPECT_NEAR(x[i], 1.0 / (d + 1), 1e-7);
  // A zero Hessian is solved in the pseudo-inverse sense (Δ = 0): stationary, no step.
  const VectorXd x0 = x;
  step = DampedNewtonStep(x, *phi(x), VectorXd::Ones(d), MatrixXd::Zero(d, d), phi);
  EXPECT_EQ(step.status, NewtonStep::Status::kStationary);
  EXPECT_EQ(x, x0);
  // A non-finite gradient gives no usable direction: no step, decrement NaN.
  VectorXd bad = VectorXd::Ones(d);
  bad[0] = std::nan("");
  step = DampedNewtonStep(x, *phi(x), bad, MatrixXd::Identity(d, d), phi);
  EXPECT_EQ(step.status, NewtonStep::Status::kSingularHessian);
  EXPECT_TRUE(std::isnan(step.decrement));
  EXPECT_EQ(x, x0);
  // An ascent direction that leaves the domain at every step length: no step.
  step = DampedNewtonStep(x, 1e300, VectorXd::Ones(d), MatrixXd::Identity(d, d), phi);
  EXPECT_EQ(step.status, NewtonStep::Status::kNoAscent);
  EXPECT_EQ(x, x0);
}

TEST(DampedNewton, TheSquareRootRouteTakesTheSameSteps) {
  // The simplex barrier of MaximizesALogBarrier with H = JᵀJ, J = [diag(1/x); 1ᵀ/rest]: the
  // QR route gives the same iterates as the LDLᵀ one and ends stationary at the center.
  const int d = 3;
  const auto phi = SimplexLogBarrier;
  VectorXd x = VectorXd::Constant(d, 0.01), y;
  x[0] = 0.9;
  y = x;
  NewtonStep a, b;
  int it = 0;
  for (; it < 100; ++it) {
    const double rest = 1.0 - x.sum();
    const VectorXd g = x.cwiseInverse() - VectorXd::Constant(d, 1.0 / rest);
    MatrixXd J(d + 1, d);
    J.topRows(d) = x.cwiseInverse().asDiagonal();
    J.row(d).setConstant(1.0 / rest);
    a = DampedNewtonStepFromRoot(x, *phi(x), g, J, phi);
    b = DampedNewtonStep(y, *phi(y), g, J.transpose() * J, phi);
    ASSERT_EQ(a.status, b.status) << it;
    EXPECT_NEAR(a.decrement, b.decrement, 1e-10 * (1.0 + b.decrement)) << it;
    EXPECT_LT((x - y).norm(), 1e-12) << it;
    y = x;  // the same point for the next comparison
    if (a.status != NewtonStep::Status::kMoved) break;
  }
  EXPECT_EQ(a.status, NewtonStep::Status::kStationary) << ToString(a.status);
  EXPECT_LT(it, 40);
  for (int i = 0; i < d; ++i) EXPECT_NEAR(x[i], 1.0 / (d + 1), 1e-7);
  // A zero column or a rank-deficient J: no step, decrement NaN.
  const VectorXd x0 = x;
  MatrixXd J = MatrixXd::Identity(d + 1, d);
  J.col(1).setZero();
  a = DampedNewtonStepFromRoot(x, *phi(x), VectorXd::Ones(d), J, phi);
  EXPECT_EQ(a.status, NewtonStep::Status::kSingularHessian);
  EXPECT_TRUE(std::isnan(a.decrement));
  J = MatrixXd::Identity(d + 1, d);
  J.col(2) = J.col(0) + J.col(1);
  a = DampedNewtonStepFromRoot(x, *phi(x), VectorXd::Ones(d), J, phi);
  EXPECT_EQ(a.status, NewtonStep::Status::kSingularHessian);
  EXPECT_EQ(x, x0);
}

TEST(DampedNewton, AnIndefiniteSolveIsNoStep) {
  // H = diag(1, −1) is not a barrier Hessian (H ⪰ 0): with g = (0, 1), λ² = gᵀH⁻¹g = −1 —
  // once passed as "stationary" (λ² ≤ 1e-14), which let a barrier path claim centrality.
  auto phi = [](const VectorXd& v) -> std::optional<double> { return -v.squaredNorm(); };
  VectorXd x = VectorXd::Zero(2);
  MatrixXd H = MatrixXd::Identity(2, 2);
  H(1, 1) = -1.0;
  NewtonStep s = DampedNewtonStep(x, 0.0, VectorXd::Unit(2, 1), H, phi);
  EXPECT_EQ(s.status, NewtonStep::Status::kSingularHessian) << ToString(s.status);
  EXPECT_TRUE(std::isnan(s.decrement));
  // g = (1, 0): λ² = 1 > 0, but the factorization has a negative pivot. Accepted by default
  // (the certificate search's phase one uses the direction), refused with positive_pivots.
  s = DampedNewtonStep(x, 0.0, VectorXd::Unit(2, 0), H, phi);
  EXPECT_EQ(s.status, NewtonStep::Status::kNoAscent) << ToString(s.status);  // φ falls
  EXPECT_NEAR(s.decrement, 1.0, 1e-15);
  s = DampedNewtonStep(x, 0.0, VectorXd::Unit(2, 0), H, phi, 1.0, /*positive_pivots=*/true);
  EXPECT_EQ(s.status, NewtonStep::Status::kSingularHessian) << ToString(s.status);
  EXPECT_EQ(x, VectorXd::Zero(2));
}

// A rows × K square root of a Newton Hessian: uniform entries, columns scaled over six
// decades (1e-3 … 1e3).
MatrixXd RandomRoot(std::mt19937& rng, int rows, int K) {
  MatrixXd J(rows, K);
  for (int i = 0; i < J.rows(); ++i)
    for (int k = 0; k < K; ++k) J(i, k) = testing::Uniform(rng, -1.0, 1.0);
  for (int k = 0; k < K; ++k) J.col(k) *= std::pow(10.0, 6.0 * k / (K - 1) - 3.0);
  return J;
}

TEST(DampedNewton, LargeSystemsTakeTheBlockedRoutesToTheSameStep) {
  // K = 120 ≥ kBlockedCholeskyMinSize: H = JᵀJ with a random 300 × 120 J whose columns span
  // six decades. The Jacobi-scaled Cholesky (positive_pivots) and the plain LDLᵀ give the
  // same step, and so does the blocked QR of J; a dependent column goes to the pivoted QR,
  // which finds the rank short. An indefinite H is refused.
  std::mt19937 rng(64);
  const int K = 120;
  const MatrixXd J = RandomRoot(rng, 300, K);
  VectorXd g(K);
  for (int k = 0; k < K; ++k) g[k] = testing::Uniform(rng, -1.0, 1.0);
  const MatrixXd H = J.transpose() * J;
  NewtonSystemWorkspace w;
  const NewtonDirection chol = SolveNewtonSystem(g, H, 1.0, /*positive_pivots=*/true, &w);
  const NewtonDirection ldlt = SolveNewtonSystem(g, H);
  ASSERT_TRUE(chol.solved && ldlt.solved);
  EXPECT_LT((chol.step - ldlt.step).norm(), 1e-8 * ldlt.step.norm());
  EXPECT_NEAR(chol.decrement, ldlt.decrement, 1e-10 * ldlt.decrement);
  NewtonRootWorkspace rw;
  const NewtonDirection qr = SolveNewtonSystemFromRoot(g, J, 1.0, &rw);
  ASSERT_TRUE(qr.solved);
  EXPECT_LT((qr.step - ldlt.step).norm(), 1e-8 * ldlt.step.norm());
  EXPECT_NEAR(qr.decrement, ldlt.decrement, 1e-10 * ldlt.decrement);
  // The same workspace again: conjugate gradients preconditioned with that QR's own factor,
  // the same answer to round-off.
  const NewtonDirection again = SolveNewtonSystemFromRoot(g, J, 1.0, &rw);
  ASSERT_TRUE(again.solved);
  EXPECT_LT((again.step - qr.step).norm(), 1e-12 * qr.step.norm());
  EXPECT_NEAR(again.decrement, qr.decrement, 1e-12 * qr.decrement);
  // Column 7 a combination of columns 3 and 5: the blocked QR's |R_77| falls below 1e-8 of
  // the largest, the pivoted QR decides the rank (K − 1): no step.
  MatrixXd Jn = J;
  Jn.col(7) = J.col(3) / J.col(3).norm() + J.col(5) / J.col(5).norm();
  EXPECT_FALSE(SolveNewtonSystemFromRoot(g, Jn).solved);
  MatrixXd Hi = H;
  Hi(0, 0) = -Hi(0, 0);
  EXPECT_FALSE(SolveNewtonSystem(g, Hi, 1.0, /*positive_pivots=*/true, &w).solved);
}

TEST(DampedNewton, TheSquareRootRoutePreconditionsWithTheLastFactor) {
  // H₀ = J₀ᵀJ₀ factored by QR (K = 120, columns over six decades); then J₁ = (I + E)J₀ with
  // ‖E‖ ~ 1e-2, a Hessian within a few per cent of H₀ (what a Newton step inside the Dikin
  // ellipsoid of a self-concordant barrier gives): the conjugate gradients preconditioned
  // with H₀'s factor give the fresh QR's step of J₁ to their forcing η and keep H₀'s factor
  // (its scaling D₀ is still the workspace's). An unrelated J₂ (another random matrix): the
  // CG either converges or gives way to a QR of J₂, and the step is J₂'s either way.
  std::mt19937 rng(65);
  const int K = 120;
  const MatrixXd J0 = RandomRoot(rng, 300, K);
  VectorXd g(K);
  for (int k = 0; k < K; ++k) g[k] = testing::Uniform(rng, -1.0, 1.0);
  NewtonRootWorkspace rw;
  ASSERT_TRUE(SolveNewtonSystemFromRoot(g, J0, 1.0, &rw).solved);
  ASSERT_TRUE(rw.factored);
  const VectorXd d0 = rw.d;
  MatrixXd E(J0.rows(), J0.rows());
  for (int i = 0; i < E.rows(); ++i)
    for (int k = 0; k < E.cols(); ++k)
      E(i, k) = testing::Uniform(rng, -1e-2, 1e-2) / std::sqrt(double(E.rows()));
  const MatrixXd J1 = J0 + E * J0;  // (1 − ‖E‖)²H₀ ⪯ H₁ ⪯ (1 + ‖E‖)²H₀
  const NewtonDirection cg = SolveNewtonSystemFromRoot(g, J1, 1.0, &rw);
  const NewtonDirection fresh = SolveNewtonSystemFromRoot(g, J1);
  ASSERT_TRUE(cg.solved && fresh.solved);
  EXPECT_EQ(rw.d, d0);  // no new QR: the CG answered
  // The inexact step's error in the H₁ norm is below √c·η·λ₀ (c ≈ (1 + ‖E‖)²/(1 − ‖E‖)²,
  // λ₀ ≈ λ, η ≤ kRootCgForcing), and by Galerkin orthogonality CG's λ² = gᵀx falls short of
  // gᵀH⁻¹g by exactly that error squared.
  const MatrixXd H1 = J1.transpose() * J1;
  const double err = std::sqrt((cg.step - fresh.step).dot(H1 * (cg.step - fresh.step)));
  EXPECT_LT(err, 1.2 * kRootCgForcing * std::sqrt(fresh.decrement));
  EXPECT_NEAR(fresh.decrement - cg.decrement, err * err,
              1e-3 * err * err + 1e-12 * fresh.decrement);
  const MatrixXd J2 = RandomRoot(rng, 300, K);
  const NewtonDirection far = SolveNewtonSystemFromRoot(g, J2, 1.0, &rw);
  const NewtonDirection far_fresh = SolveNewtonSystemFromRoot(g, J2);
  ASSERT_TRUE(far.solved && far_fresh.solved);
  const MatrixXd H2 = J2.transpose() * J2;
  const double err2 = std::sqrt((far.step - far_fresh.step).dot(H2 * (far.step - far_fresh.step)));
  if (rw.d != d0) {  // a new QR: the exact step
    EXPECT_LT(err2, 1e-6 * std::sqrt(far_fresh.decrement));
    EXPECT_NEAR(far.decrement, far_fresh.decrement, 1e-10 * far_fresh.decrement);
  } else {  // CG with an unrelated preconditioner converged: still a Galerkin step
    EXPECT_NEAR(far_fresh.decrement - far.decrement, err2 * err2,
                1e-3 * err2 * err2 + 1e-12 * far_fresh.decrement);
  }
}

TEST(DampedNewton, TheRegularizedDirectionBoundsTheDecrementFromBelow) {
  // Well conditioned (K = 100, H = JᵀJ with a 250 × 100 random J): the regularized step is
  // the Newton step to ~δ·cond and its λ² at most the exact one. Ill conditioned (column 9
  // within 1e-9 of a combination of columns 2 and 4): the regularized λ² is still a lower
  // bound on the exact one (from the QR of J, which holds that condition's square root), and
  // far below it: the damped flat direction is where that decrement lives. Bad input: none.
  std::mt19937 rng(66);
  const int K = 100;
  MatrixXd J(250, K);
  for (int i = 0; i < J.rows(); ++i)
    for (int k = 0; k < K; ++k) J(i, k) = testing::Uniform(rng, -1.0, 1.0);
  VectorXd g(K);
  for (int k = 0; k < K; ++k) g[k] = testing::Uniform(rng, -1.0, 1.0);
  const MatrixXd H = J.transpose() * J;
  const NewtonDirection exact = SolveNewtonSystem(g, H, 1.0, /*positive_pivots=*/true);
  const NewtonDirection reg = SolveRegularizedNewtonSystem(g, H);
  ASSERT_TRUE(exact.solved && reg.solved);
  EXPECT_LT((reg.step - exact.step).norm(), 1e-8 * exact.step.norm());
  EXPECT_LE(reg.decrement, exact.decrement * (1.0 + 1e-12));
  MatrixXd Jb = J;
  Jb.col(9) = J.col(2) + J.col(4);
  for (int i = 0; i < Jb.rows(); ++i) Jb(i, 9) += 1e-9 * testing::Uniform(rng, -1.0, 1.0);
  const MatrixXd Hb = Jb.transpose() * Jb;
  const NewtonDirection root = SolveNewtonSystemFromRoot(g, Jb);
  const NewtonDirection regb = SolveRegularizedNewtonSystem(g, Hb, 2.0);
  ASSERT_TRUE(root.solved && regb.solved);
  EXPECT_LE(2.0 * regb.decrement, root.decrement * (1.0 + 1e-6));  // scale 2 halves λ²
  EXPECT_LT(2.0 * regb.decrement, 1e-3 * root.decrement);
  MatrixXd Hneg = H;
  Hneg(3, 3) = 0.0;
  EXPECT_FALSE(SolveRegularizedNewtonSystem(g, Hneg).solved);
  EXPECT_FALSE(SolveRegularizedNewtonSystem(g.head(K - 1), H).solved);
  EXPECT_FALSE(SolveRegularizedNewtonSystem(g, H.leftCols(K - 1)).solved);
  VectorXd gn = g;
  gn[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(SolveRegularizedNewtonSystem(gn, H).solved);
}

}  // namespace
}  // namespace adrcert
