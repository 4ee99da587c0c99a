// The discrete guardian (unit_circle_guardian.h): a box is proved free of eigenvalues on the
// unit circle only when no matrix in it has one. Reference: the spectra of sampled points of
// each box (Eigen's QR in double, far from the circle) and matrices with eigenvalues exactly
// on the circle by construction.

#include "adrcert/numerics/unit_circle_guardian.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <random>

namespace adrcert {
namespace {

using Eigen::MatrixXd;

MatrixXd Rotation(double theta) {
  MatrixXd R(2, 2);
  R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  return R;
}

// V·blockdiag(blocks)·V⁻¹ for a random, moderately conditioned V.
MatrixXd Similar(const MatrixXd& D, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = D.rows();
  MatrixXd V = MatrixXd::Identity(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) V(i, j) += 0.3 * u(rng);
  return V * D * V.inverse();
}

TEST(UnitCircleGuardian, EigenvaluesOnTheCircleAreNeverExcluded) {
  std::mt19937 rng(41);
  int checked = 0;
  for (const double theta : {0.0, 1e-6, 0.3, 2.0, M_PI}) {
    // e^{±iθ} (θ = 0: the double eigenvalue 1; θ = π: −1), beside stable and unstable modes.
    MatrixXd D = MatrixXd::Zero(4, 4);
    D.topLeftCorner(2, 2) = Rotation(theta);
    D(2, 2) = 0.5;
    D(3, 3) = -3.0;
    EXPECT_FALSE(ExcludesUnitCircle(EnclosedMatrix::Exact(D))) << theta;
    EXPECT_FALSE(ExcludesUnitCircle(EnclosedMatrix::Exact(D), {2, 1, 1})) << theta;
    // The same spectrum in other coordinates: the rounding of V D V⁻¹ puts the eigenvalues
    // within ~1e-15 of the circle, and a box of that radius holds the exact similar matrix.
    const MatrixXd A = Similar(D, rng);
    EXPECT_FALSE(ExcludesUnitCircle({A, MatrixXd::Constant(4, 4, 1e-13)})) << theta;
    checked += 3;
  }
  // A real eigenvalue at ±1 alone.
  for (const double lam : {1.0, -1.0}) {
    MatrixXd D = MatrixXd::Zero(3, 3);
    D.diagonal() << lam, 0.2, 5.0;
    EXPECT_FALSE(ExcludesUnitCircle(EnclosedMatrix::Exact(D))) << lam;
    ++checked;
  }
  EXPECT_EQ(checked, 17);
}

TEST(UnitCircleGuardian, ProvesPointsAwayFromTheCircle) {
  MatrixXd D = MatrixXd::Zero(5, 5);
  D.topLeftCorner(2, 2) = 0.9 * Rotation(0.4);
  D(2, 2) = 0.999;  // a slow mode close to 1, as a sampled loop's
  D(3, 3) = -0.2;
  D(4, 4) = 1.5;  // and one outside: the proof does not need the matrix Schur
  EXPECT_TRUE(ExcludesUnitCircle(EnclosedMatrix::Exact(D)));
  EXPECT_TRUE(ExcludesUnitCircle(EnclosedMatrix::Exact(D), {2, 1, 1, 1}));
  EXPECT_TRUE(ExcludesUnitCircle({D, MatrixXd::Constant(5, 5, 1e-5)}, {2, 1, 1, 1}));
  // A box that reaches the slow mode's distance from the circle is not proved.
  EXPECT_FALSE(ExcludesUnitCircle({D, MatrixXd::Constant(5, 5, 2e-3)}, {2, 1, 1, 1}));
}

// Random boxes: whenever the guardian proves one, every sampled matrix of it (its vertices
// among the samples' extremes, random points inside) has the same number of eigenvalues inside
// the disc and none near the circle; boxes whose samples do cross are never proved.
TEST(UnitCircleGuardian, RandomBoxesAgreeWithSampledSpectra) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int proved = 0, crossing = 0, boxes = 0, wrong = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 5;
    MatrixXd D = MatrixXd::Zero(n, n);
    // Moduli over [0.3, 1.5], a share of them within 2 % of the circle.
    const auto modulus = [&] {
      return u(rng) < 0.3 ? 1.0 + 0.02 * (2 * u(rng) - 1) : 0.3 + 1.2 * u(rng);
    };
    for (int i = 0; i < n; ++i) {
      if (i + 1 < n && u(rng) < 0.4) {
        D.block(i, i, 2, 2) = modulus() * Rotation(3.0 * u(rng));
        ++i;
      } else {
        D(i, i) = (u(rng) < 0.5 ? -1.0 : 1.0) * modulus();
      }
    }
    const MatrixXd A = Similar(D, rng);
    const double eps = std::pow(10.0, -6.0 + 5.0 * u(rng));
    const EnclosedMatrix box{A, eps * A.cwiseAbs().array() + eps * 1e-2};
    ++boxes;
    int inside_first = -1;
    bool crosses = false;
    double closest = 1e300;
    for (int s = 0; s < 200; ++s) {
      MatrixXd X = A;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          const double t = s < 2 ? (s == 0 ? -1.0 : 1.0) : 2.0 * u(rng) - 1.0;
          X(i, j) += t * box.rad(i, j);
        }
      const Eigen::VectorXd mod = Eigen::EigenSolver<MatrixXd>(X).eigenvalues().cwiseAbs();
      int inside = 0;
      for (int k = 0; k < n; ++k) {
        inside += mod[k] < 1.0;
        closest = std::min(closest, std::abs(mod[k] - 1.0));
      }
      if (inside_first < 0) inside_first = inside;
      crosses = crosses || inside != inside_first;
    }
    const bool excluded = ExcludesUnitCircle(box);
    if (crosses) ++crossing;
    if (excluded) {
      ++proved;
      if (crosses || closest < 1e-12) {
        ++wrong;
        ADD_FAILURE() << "trial " << trial << ": proved, but a sample has an eigenvalue " << closest
                      << " from the circle" << (crosses ? " (and crosses)" : "");
      }
    }
  }
  std::printf("[guardian] %d boxes: %d proved, %d with sampled crossings, %d wrong\n", boxes,
              proved, crossing, wrong);
  EXPECT_EQ(boxes, 300);
  EXPECT_GE(proved, 100);
  EXPECT_GE(crossing, 20);
  EXPECT_EQ(wrong, 0);
}

TEST(UnitCircleGuardian, RejectsBlocksThatDoNotPartition) {
  const EnclosedMatrix A = EnclosedMatrix::Exact(MatrixXd::Identity(3, 3) * 0.5);
  EXPECT_THROW(ExcludesUnitCircle(A, {2, 2}), std::invalid_argument);
  EXPECT_THROW(ExcludesUnitCircle(A, {3, 0}), std::invalid_argument);
  EXPECT_TRUE(ExcludesUnitCircle(A, {1, 2}));
}

}  // namespace
}  // namespace adrcert
