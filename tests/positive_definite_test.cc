#include "adrcert/numerics/positive_definite.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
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

TEST(PositiveDefinite, GeneralizedLambdaMin) {
  // Q = diag(2, 6), P = diag(1, 3): generalized eigenvalues 2, 2.
  const Eigen::Matrix2d Q = Eigen::Vector2d(2, 6).asDiagonal();
  const Eigen::Matrix2d P = Eigen::Vector2d(1, 3).asDiagonal();
  EXPECT_NEAR(GeneralizedLambdaMin(Q, P), 2.0, 1e-14);
  Eigen::Matrix2d R;
  R << 0.0, 1.0, 1.0, 0.0;  // P = I: eigenvalues ±1
  EXPECT_NEAR(GeneralizedLambdaMin(R, Eigen::Matrix2d::Identity()), -1.0, 1e-14);
  EXPECT_THROW(GeneralizedLambdaMin(Q, -P), std::invalid_argument);
  EXPECT_THROW(GeneralizedLambdaMin(Q, Eigen::Matrix3d::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace adrcert
