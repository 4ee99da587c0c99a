#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/verified.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

namespace adrcert {
namespace {

TEST(PositiveDefinite, ScaleInvariantDecision) {
  // diag(1e-8, 1e8) with a correlation of 0.5 is PD; badly scaled but D Q D is well-posed.
  Eigen::Matrix2d Q;
  Q << 1e-8, 0.5, 0.5, 1e8;
  const PositiveDefiniteCheck c = CheckPositiveDefinite(Q, kDefaultPositiveDefiniteMargin, true);
  EXPECT_TRUE(c.positive_definite);
  EXPECT_NEAR(c.scaled_lambda_min, 0.5, 1e-14);  // eigenvalues of [1 .5; .5 1]
  Q(0, 1) = Q(1, 0) = 1.5;                       // correlation 1.5: indefinite
  EXPECT_FALSE(CheckPositiveDefinite(Q).positive_definite);
}

TEST(PositiveDefinite, MarginIsRespected) {
  // Scaled λ_min = 1 − ρ for [1 ρ; ρ 1]: rejected when 1 − ρ ≤ δ.
  for (double gap : {1e-12, 1e-11}) {
    Eigen::Matrix2d Q;
    Q << 1, 1 - gap, 1 - gap, 1;
    EXPECT_FALSE(CheckPositiveDefinite(Q).positive_definite) << gap;
    EXPECT_TRUE(CheckPositiveDefinite(Q, 0.0).positive_definite) << gap;
  }
  Eigen::Matrix2d Q;
  Q << 1, 1 - 1e-8, 1 - 1e-8, 1;
  EXPECT_TRUE(CheckPositiveDefinite(Q).positive_definite);
}

TEST(PositiveDefinite, NonPositiveDiagonalAndBadInput) {
  Eigen::Matrix2d Q;
  Q << 0, 0, 0, 1;
  const PositiveDefiniteCheck c = CheckPositiveDefinite(Q, kDefaultPositiveDefiniteMargin, true);
  EXPECT_FALSE(c.positive_definite);
  EXPECT_EQ(c.scaled_lambda_min, 0.0);
  EXPECT_THROW(CheckPositiveDefinite(Eigen::MatrixXd(2, 3)), std::invalid_argument);
  EXPECT_THROW(CheckPositiveDefinite(Eigen::Matrix2d::Identity(), -1.0), std::invalid_argument);
  EXPECT_THROW(CheckPositiveDefinite(Eigen::Matrix2d::Identity(), 1.0), std::invalid_argument);
}

// The in-place variant decides as CheckPositiveDefinite on matrices at the margin's edge:
// random badly scaled, slightly asymmetric Q = D(C + τI)D with C's λ_min shifted to
// τ ∈ ±(margin·[0.5, 2]) and around 0, and the bad inputs of the test above.
TEST(PositiveDefinite, InPlaceDecidesTheSame) {
  std::mt19937 rng(1219);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int yes = 0, no = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 1 + trial % 7;
    Eigen::MatrixXd G(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) G(i, j) = u(rng);
    Eigen::MatrixXd C = G * G.transpose();
    const Eigen::VectorXd s = C.diagonal().cwiseSqrt().cwiseInverse();
    C = s.asDiagonal() * C * s.asDiagonal();
    const double lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues()[0];
    const double margins[] = {0.0, 1e-10, 1e-6};
    const double margin = margins[trial % 3];
    const double tau = (trial % 2 ? 1.0 : -1.0) * (0.5 + 1.5 * (u(rng) + 1.0) / 2.0) * margin;
    C.diagonal().array() += tau - lmin + margin;
    Eigen::MatrixXd Q = C;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        Q(i, j) *= std::pow(10.0, 3.0 * (i + j) / 7.0);  // a congruence D C D
        if (i != j) Q(i, j) *= 1.0 + 1e-13 * u(rng);  // asymmetric round-off
      }
    const bool expected = CheckPositiveDefinite(Q, margin).positive_definite;
    Eigen::MatrixXd W = Q;
    EXPECT_EQ(PositiveDefiniteInPlace(W, margin), expected) << trial;
    (expected ? yes : no) += 1;
  }
  EXPECT_GT(yes, 50);  // both answers occur
  EXPECT_GT(no, 50);
  Eigen::Matrix2d Z;
  Z << 0, 0, 0, 1;
  EXPECT_FALSE(PositiveDefiniteInPlace(Z));
  Eigen::MatrixXd R(2, 3);
  EXPECT_THROW(PositiveDefiniteInPlace(R), std::invalid_argument);
  Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(PositiveDefiniteInPlace(I, 1.0), std::invalid_argument);
}

TEST(PositiveDefinite, GeneralizedLambdaMin) {
  // Q = diag(2, 6), P = diag(1, 3): generalized eigenvalues 2, 2.
  const Eigen::Matrix2d Q = Eigen::Vector2d(2, 6).asDiagonal();
  const Eigen::Matrix2d P = Eigen::Vector2d(1, 3).asDiagonal();
  EXPECT_NEAR(GeneralizedLambdaMin(Q, P).value(), 2.0, 1e-14);
  Eigen::Matrix2d R;
  R << 0.0, 1.0, 1.0, 0.0;  // P = I: eigenvalues ±1
  EXPECT_NEAR(GeneralizedLambdaMin(R, Eigen::Matrix2d::Identity()).value(), -1.0, 1e-14);
  // P not positive definite is a numerical outcome (empty), not a bad argument.
  EXPECT_FALSE(GeneralizedLambdaMin(Q, -P).has_value());
  EXPECT_THROW(GeneralizedLambdaMin(Q, Eigen::Matrix3d::Identity()), std::invalid_argument);
}

// The proved lower bound lies below the exact μ = 2 and within 1e-10 of it, and a pencil
// whose μ is 1e-9 (Q = diag(1e-9, 1), P = I) keeps a bound below 1e-9 (the reported margin
// of a nearly singular certificate never exceeds the truth).
TEST(PositiveDefinite, VerifiedGeneralizedLambdaMinIsALowerBound) {
  const Eigen::Matrix2d Q = Eigen::Vector2d(2, 6).asDiagonal();
  const Eigen::Matrix2d P = Eigen::Vector2d(1, 3).asDiagonal();
  const std::optional<double> c = VerifiedGeneralizedLambdaMin(Q, P);
  ASSERT_TRUE(c.has_value());
  EXPECT_LE(*c, 2.0);
  EXPECT_GT(*c, 2.0 * (1.0 - 1e-10));
  Eigen::Matrix2d S = Eigen::Vector2d(8.343950e-10, 1.0).asDiagonal();
  const std::optional<double> d = VerifiedGeneralizedLambdaMin(S, Eigen::Matrix2d::Identity());
  ASSERT_TRUE(d.has_value());
  EXPECT_LE(*d, 8.343950e-10);
  EXPECT_FALSE(VerifiedGeneralizedLambdaMin(-Q, P).has_value());
}

}  // namespace
}  // namespace adrcert
