#include "adrcert/numerics/lyapunov.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

#include "adrcert/analysis/error_dynamics.h"
#include "test_util.h"

namespace adrcert {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Independent reference: (I ⊗ Hᵀ + Hᵀ ⊗ I) vec(P) = −vec(Q), solved by LU.
Eigen::MatrixXd KroneckerSolve(const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q) {
  const Eigen::Index N = H.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(N * N, N * N);
  const Eigen::MatrixXd Ht = H.transpose();
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = 0; i < N; ++i)
      for (Eigen::Index k = 0; k < N; ++k) {
        K(j * N + i, j * N + k) += Ht(i, k);  // (I ⊗ Hᵀ): Hᵀ P
        K(j * N + i, k * N + i) += H(k, j);   // (Hᵀ ⊗ I): P H
      }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), N * N);
  const Eigen::VectorXd p = K.partialPivLu().solve(-q);
  return Eigen::Map<const Eigen::MatrixXd>(p.data(), N, N);
}

// Backward-error style bound: ‖HᵀP + PH + Q‖ ≤ c·ε·N·(2‖H‖‖P‖ + ‖Q‖).
void ExpectSmallResidual(const Eigen::MatrixXd& H, const Eigen::MatrixXd& Q,
                         const LyapunovSolution& s, double c = 10.0) {
  const double res = (H.transpose() * s.P + s.P * H + Q).norm();
  const double scale = 2.0 * H.norm() * s.P.norm() + Q.norm();
  EXPECT_LE(res, c * kEps * H.rows() * scale);
  EXPECT_NEAR(s.relative_residual, res / Q.norm(), 1e-3 * res / Q.norm() + 1e-300);
}

TEST(Lyapunov, ControllerBlockClosedForm) {
  // Hc = [0 1; −a −b], Q = I: p12 = 1/(2a), p22 = (1+a)/(2ab), p11 = (1+a)/(2b) + b/(2a)
  // (solved by hand from the three scalar equations).
  const double a = 1.0, b = 2.0;
  const Eigen::MatrixXd H = Hc(Eigen::VectorXd::Constant(1, a), Eigen::VectorXd::Constant(1, b));
  const LyapunovSolution s = SolveContinuousLyapunov(H, Eigen::Matrix2d::Identity());
  EXPECT_NEAR(s.P(0, 1), 1.0 / (2 * a), 1e-15);
  EXPECT_NEAR(s.P(1, 0), 1.0 / (2 * a), 1e-15);
  EXPECT_NEAR(s.P(1, 1), (1 + a) / (2 * a * b), 1e-15);
  EXPECT_NEAR(s.P(0, 0), (1 + a) / (2 * b) + b / (2 * a), 1e-15);
}

TEST(Lyapunov, TriplePoleBandwidthObserver) {
  // H̄o for K̄o = (3, 3, 1): a triple eigenvalue at −1 (defective), the bandwidth case.
  for (int n : {1, 2, 3}) {
    const Eigen::MatrixXd H =
        Ho(Eigen::VectorXd::Constant(n, 3.0), Eigen::VectorXd::Constant(n, 3.0),
           Eigen::VectorXd::Constant(n, 1.0));
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(3 * n, 3 * n);
    const LyapunovSolution s = SolveContinuousLyapunov(H, Q);
    const Eigen::MatrixXd ref = KroneckerSolve(H, Q);
    EXPECT_LE((s.P - ref).norm(), 1e-12 * ref.norm()) << "n = " << n;
    ExpectSmallResidual(H, Q, s);
    EXPECT_LE(s.relative_residual, 1e-13);
    EXPECT_TRUE(s.P.isApprox(s.P.transpose(), 0.0));
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s.P).eigenvalues()(0), 0.0);
  }
}

TEST(Lyapunov, RepeatedRealAndComplexEigenvalues) {
  // Block-diagonal with a repeated complex pair −1 ± 2i and a repeated real −0.5,
  // rotated by a fixed orthogonal matrix.
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(6, 6);
  D.block<2, 2>(0, 0) << -1, 2, -2, -1;
  D.block<2, 2>(2, 2) << -1, 2, -2, -1;
  D(4, 4) = -0.5;
  D(5, 5) = -0.5;
  D(4, 5) = 1.0;
  std::mt19937 rng(11);
  const Eigen::MatrixXd Qr =
      Eigen::HouseholderQR<Eigen::MatrixXd>(testing::RandomSpd(rng, 6)).householderQ();
  const Eigen::MatrixXd H = Qr * D * Qr.transpose();
  const Eigen::MatrixXd Q = testing::RandomSpd(rng, 6);
  const LyapunovSolution s = SolveContinuousLyapunov(H, Q);
  EXPECT_LE((s.P - KroneckerSolve(H, Q)).norm(), 1e-12 * s.P.norm());
  ExpectSmallResidual(H, Q, s);
}

TEST(Lyapunov, RandomStableAgainstKronecker) {
  std::mt19937 rng(20261213);
  for (int N : {1, 2, 3, 5, 8, 13, 21, 40}) {
    for (int rep = 0; rep < 3; ++rep) {
      Eigen::MatrixXd H(N, N);
      for (int i = 0; i < N; ++i)
        for (int j = 0; j < N; ++j) H(i, j) = testing::Uniform(rng, -1.0, 1.0);
      const double alpha = H.eigenvalues().real().maxCoeff();
      H -= (alpha + testing::Uniform(rng, 0.05, 1.0)) * Eigen::MatrixXd::Identity(N, N);
      const Eigen::MatrixXd Q = testing::RandomSpd(rng, N);
      const LyapunovSolution s = SolveContinuousLyapunov(H, Q);
      const Eigen::MatrixXd ref = KroneckerSolve(H, Q);
      // Both are backward stable; the forward difference is bounded by cond · ε.
      EXPECT_LE((s.P - ref).norm(), 1e-9 * ref.norm()) << "N = " << N;
      ExpectSmallResidual(H, Q, s);
    }
  }
}

// One Schur form for several right sides (iterative refinement): the same P as the one-shot
// solver, bit for bit, and a refinement step from the residual does not move an accurate P.
TEST(Lyapunov, FactoredSolverGivesTheOneShotSolutions) {
  std::mt19937 rng(1217);
  for (int N : {1, 2, 6, 15}) {
    Eigen::MatrixXd H(N, N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) H(i, j) = testing::Uniform(rng, -1.0, 1.0);
    H -= (H.eigenvalues().real().maxCoeff() + 0.1) * Eigen::MatrixXd::Identity(N, N);
    const ContinuousLyapunovSolver solver(H);
    for (int rep = 0; rep < 2; ++rep) {
      const Eigen::MatrixXd Q = testing::RandomSpd(rng, N);
      const LyapunovSolution a = solver.Solve(Q), b = SolveContinuousLyapunov(H, Q);
      EXPECT_EQ(a.P, b.P) << "N = " << N;
      EXPECT_EQ(a.relative_residual, b.relative_residual);
      const Eigen::MatrixXd R = Q + H.transpose() * a.P + a.P * H;           // round-off
      const Eigen::MatrixXd dP = solver.Solve(0.5 * (R + R.transpose())).P;  // the correction
      EXPECT_LE(dP.norm(), 1e-12 * a.P.norm()) << "N = " << N;
    }
  }
  Eigen::Matrix2d Hs;
  Hs << 1, 0, 0, -1;  // λ1 + λ2 = 0: no unique solution, refused at construction
  EXPECT_THROW(ContinuousLyapunovSolver{Hs}, std::invalid_argument);
  // TryFactor: the same refusal as an empty result (VerifyHurwitz's undecided, no exception
  // on that path); the same solutions where it factors; bad input still throws.
  EXPECT_FALSE(ContinuousLyapunovSolver::TryFactor(Hs).has_value());
  Eigen::Matrix2d Hrot;
  Hrot << 0, 1, -1, 0;  // ±i
  EXPECT_FALSE(ContinuousLyapunovSolver::TryFactor(Hrot).has_value());
  {
    Eigen::MatrixXd H(4, 4);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) H(i, j) = testing::Uniform(rng, -1.0, 1.0);
    H -= (H.eigenvalues().real().maxCoeff() + 0.1) * Eigen::MatrixXd::Identity(4, 4);
    const std::optional<ContinuousLyapunovSolver> tried = ContinuousLyapunovSolver::TryFactor(H);
    ASSERT_TRUE(tried.has_value());
    const Eigen::MatrixXd Q = testing::RandomSpd(rng, 4);
    EXPECT_EQ(tried->Solve(Q).P, SolveContinuousLyapunov(H, Q).P);
  }
  EXPECT_THROW(ContinuousLyapunovSolver::TryFactor(Eigen::MatrixXd::Identity(2, 3)),
               std::invalid_argument);
  Eigen::Matrix2d Hn = -Eigen::Matrix2d::Identity();
  Hn(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(ContinuousLyapunovSolver::TryFactor(Hn), std::invalid_argument);
  const ContinuousLyapunovSolver ok(-Eigen::Matrix2d::Identity());
  EXPECT_THROW(ok.Solve(Eigen::Matrix3d::Identity()), std::invalid_argument);
  Eigen::Matrix2d Qn;
  Qn << 1, 0.5, 0, 1;  // not symmetric
  EXPECT_THROW(ok.Solve(Qn), std::invalid_argument);
}

TEST(Lyapunov, ScaleInvariantResidual) {
  // Scaling H by 1e6 scales P by 1e-6; the relative residual stays at round-off level.
  const Eigen::MatrixXd H0 =
      Ho(Eigen::VectorXd::Constant(1, 3.0), Eigen::VectorXd::Constant(1, 3.0),
         Eigen::VectorXd::Constant(1, 1.0));
  const Eigen::MatrixXd Q = Eigen::Matrix3d::Identity();
  const LyapunovSolution a = SolveContinuousLyapunov(H0, Q);
  const LyapunovSolution b = SolveContinuousLyapunov(1e6 * H0, Q);
  EXPECT_LE((1e6 * b.P - a.P).norm(), 1e-12 * a.P.norm());
  EXPECT_LE(b.relative_residual, 1e-13);
}

TEST(Lyapunov, RejectsNonUniqueAndBadInput) {
  Eigen::Matrix2d H;
  H << 1, 0, 0, -1;  // λ1 + λ2 = 0
  EXPECT_THROW(SolveContinuousLyapunov(H, Eigen::Matrix2d::Identity()), std::invalid_argument);
  Eigen::Matrix2d Hz = Eigen::Matrix2d::Zero();  // 2λ = 0
  EXPECT_THROW(SolveContinuousLyapunov(Hz, Eigen::Matrix2d::Identity()), std::invalid_argument);
  Eigen::Matrix2d Hrot;
  Hrot << 0, 1, -1, 0;  // ±i: λ + conj(λ) = 0
  EXPECT_THROW(SolveContinuousLyapunov(Hrot, Eigen::Matrix2d::Identity()), std::invalid_argument);
  EXPECT_THROW(
      SolveContinuousLyapunov(Eigen::MatrixXd::Identity(2, 3), Eigen::Matrix2d::Identity()),
      std::invalid_argument);
  EXPECT_THROW(SolveContinuousLyapunov(-Eigen::Matrix2d::Identity(), Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  Eigen::Matrix2d Qn;
  Qn << 1, 0.5, 0, 1;  // not symmetric
  EXPECT_THROW(SolveContinuousLyapunov(-Eigen::Matrix2d::Identity(), Qn), std::invalid_argument);
  Eigen::Matrix2d Hnan = -Eigen::Matrix2d::Identity();
  Hnan(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SolveContinuousLyapunov(Hnan, Eigen::Matrix2d::Identity()), std::invalid_argument);
  try {
    SolveContinuousLyapunov(H, Eigen::Matrix2d::Identity());
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lambda_i + lambda_j"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace adrcert
