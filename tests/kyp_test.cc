// The KYP helpers of the robust edge (lib/src/numerics/kyp.h): the supremum of Re H(jν)
// against a closed form and a dense sweep, and the Riccati solution against the LMI it
// stands for.
#include "numerics/kyp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "adrcert/numerics/positive_definite.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::KypRiccati;
using internal::RealPartAt;
using internal::SupRealPart;

// A random Hurwitz A (eigenvalues with real parts in [−3, −0.05]), b, c: N = 5.
struct System {
  MatrixXd A;
  VectorXd b, c;
};
System RandomSystem(std::mt19937& rng) {
  const int n = 5;
  MatrixXd X(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) X(i, j) = testing::Uniform(rng, -1.0, 1.0);
  const double shift = Eigen::EigenSolver<MatrixXd>(X).eigenvalues().real().maxCoeff();
  System s;
  s.A = X - (shift + testing::LogUniform(rng, 0.05, 3.0)) * MatrixXd::Identity(n, n);
  s.b.resize(n);
  s.c.resize(n);
  for (int i = 0; i < n; ++i) {
    s.b[i] = testing::Uniform(rng, -1.0, 1.0);
    s.c[i] = testing::Uniform(rng, -1.0, 1.0);
  }
  return s;
}

// Re H(jν) on a dense log sweep, its best point refined by golden section on the bracket.
double DenseSup(const System& s) {
  double best = RealPartAt(s.A, s.b, s.c, 0.0), nu_best = 0.0;
  for (int k = 0; k <= 20000; ++k) {
    const double nu = std::pow(10.0, -4.0 + 8.0 * k / 20000.0);
    if (const double v = RealPartAt(s.A, s.b, s.c, nu); v > best) best = v, nu_best = nu;
  }
  if (nu_best == 0.0) return best;
  double a = nu_best * std::pow(10.0, -8.0 / 20000.0), b = nu_best * std::pow(10.0, 8.0 / 20000.0);
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (RealPartAt(s.A, s.b, s.c, x1) > RealPartAt(s.A, s.b, s.c, x2))
      b = x2;
    else
      a = x1;
  }
  return std::max(best, RealPartAt(s.A, s.b, s.c, 0.5 * (a + b)));
}

// H(s) = 1/(s + a): Re H(jν) = a/(a² + ν²), largest at ν = 0: 1/a.
TEST(Kyp, FirstOrderPeaksAtZeroFrequency) {
  const MatrixXd A = MatrixXd::Constant(1, 1, -2.5);
  const VectorXd one = VectorXd::Ones(1);
  const internal::RealPartPeak p = SupRealPart(A, one, one);
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(p.value, 1.0 / 2.5, 1e-15);
  EXPECT_EQ(p.nu, 0.0);
}

// H(s) = 1/(s² + 2ζs + 1): with u = 1 − ν², Re H = u/(u² + 4ζ²(1 − u)) is largest at u = 2ζ,
// where it is 1/(4ζ(1 − ζ)) (differentiate in u) — a sharp resonance for ζ = 0.01.
TEST(Kyp, LightlyDampedResonanceMatchesTheClosedForm) {
  for (double zeta : {0.3, 0.01, 1e-4}) {
    MatrixXd A(2, 2);
    A << 0.0, 1.0, -1.0, -2.0 * zeta;
    const VectorXd b = (VectorXd(2) << 0.0, 1.0).finished();
    const VectorXd c = (VectorXd(2) << 1.0, 0.0).finished();
    const internal::RealPartPeak p = SupRealPart(A, b, c);
    ASSERT_TRUE(p.ok) << zeta;
    EXPECT_NEAR(p.value * 4.0 * zeta * (1.0 - zeta), 1.0, 1e-10) << zeta;
    EXPECT_NEAR(p.nu, std::sqrt(1.0 - 2.0 * zeta), 1e-5) << zeta;
    EXPECT_EQ(p.value, RealPartAt(A, b, c, p.nu)) << zeta;  // attained: a witness
  }
}

TEST(Kyp, SupremumEqualsADenseSweep) {
  std::mt19937 rng(1310);
  for (int trial = 0; trial < 30; ++trial) {
    const System s = RandomSystem(rng);
    const internal::RealPartPeak p = SupRealPart(s.A, s.b, s.c);
    ASSERT_TRUE(p.ok) << trial;
    const double dense = DenseSup(s);
    const double scale = std::max(std::abs(dense), 1e-3 * (s.b.norm() * s.c.norm()));
    if (dense > 0.0) {
      EXPECT_NEAR(p.value, dense, 1e-9 * scale) << trial;
    } else {
      EXPECT_LE(p.value, 1e-12 * scale) << trial;  // H(j∞) = 0 is then the supremum
    }
  }
}

TEST(Kyp, RefusesAMatrixThatIsNotHurwitz) {
  MatrixXd A(2, 2);
  A << 0.6, 1.0, -1.0, -0.5;  // trace 0.1 > 0, det 0.7 > 0: a pair with real part 0.05
  const VectorXd b = VectorXd::Ones(2);
  EXPECT_FALSE(SupRealPart(A, b, b).ok);
}

// With r > 2 sup Re H the stabilizing Riccati solution makes the KYP matrix negative
// definite (its Schur complement is −qI); with r < 2 sup Re H none exists.
TEST(Kyp, RiccatiSolutionSatisfiesTheLmiAndFailsBelowTheLevel) {
  std::mt19937 rng(1311);
  int solved = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const System s = RandomSystem(rng);
    const internal::RealPartPeak p = SupRealPart(s.A, s.b, s.c);
    ASSERT_TRUE(p.ok) << trial;
    // The peak gain comes from the same grid and resolvents as PeakGainSquared's.
    EXPECT_EQ(p.peak_gain_squared, internal::PeakGainSquared(s.A, s.b)) << trial;
    const double level = std::max(p.value, 1e-3);
    const int n = static_cast<int>(s.A.rows());
    // q|x(jν)|² ≤ 0.1·level < r/2 − Re H(jν): the Riccati equation is solvable.
    const double q = 0.1 * level / internal::PeakGainSquared(s.A, s.b);
    const MatrixXd Q = q * MatrixXd::Identity(n, n);
    const double r = 2.0 * level * 1.2;
    const std::optional<MatrixXd> P = KypRiccati(s.A, s.b, s.c, r, Q);
    ASSERT_TRUE(P.has_value()) << trial;
    const VectorXd w = *P * s.b + s.c;
    const MatrixXd residual = s.A.transpose() * *P + *P * s.A + w * w.transpose() / r + Q;
    EXPECT_LE(residual.norm(), 1e-9 * (P->norm() * s.A.norm() + w.squaredNorm() / r)) << trial;
    MatrixXd M(n + 1, n + 1);
    M << s.A.transpose() * *P + *P * s.A, w, w.transpose(), -r;
    EXPECT_TRUE(CheckPositiveDefinite(-M, 0.0).positive_definite) << trial;
    EXPECT_TRUE(CheckPositiveDefinite(*P, 0.0).positive_definite) << trial;  // A Hurwitz
    if (p.value > 1e-3) {
      EXPECT_FALSE(KypRiccati(s.A, s.b, s.c, 2.0 * p.value * 0.99, 0.0 * Q).has_value()) << trial;
    }
    ++solved;
  }
  EXPECT_EQ(solved, 20);
}

// The shaped weight: q_small on the (one or two) directions of x(jν*), a larger q_big across
// them, within the frequency condition on the grid; its Riccati solution solves the KYP LMI
// and is better centred (a larger log det of the KYP matrix) than the one of q_small·I.
TEST(Kyp, ShapedWeightKeepsTheLmiAndCentresTheSolution) {
  std::mt19937 rng(1317);
  int shaped = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const System s = RandomSystem(rng);
    const internal::RealPartPeak p = SupRealPart(s.A, s.b, s.c);
    ASSERT_TRUE(p.ok) << trial;
    if (!(p.value > 1e-3)) continue;  // no tight frequency: nothing to shape
    const int n = static_cast<int>(s.A.rows());
    const double r = 2.0 * p.value * (1.0 + 1e-3);  // close to the level
    const double q = 0.5 * (r / 2.0 - p.value) / p.peak_gain_squared;
    const std::optional<MatrixXd> W = internal::ShapedKypWeight(s.A, s.b, s.c, r, p.nu, q, 0.8);
    ASSERT_TRUE(W.has_value()) << trial;
    EXPECT_LE((*W - W->transpose()).norm(), 1e-14 * W->norm()) << trial;
    const VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(*W).eigenvalues();
    EXPECT_NEAR(ev[0], q, 1e-9 * ev[n - 1]) << trial;  // the smallest is q_small
    EXPECT_GE(ev[n - 1], q * (1.0 - 1e-12)) << trial;
    const std::optional<MatrixXd> P = KypRiccati(s.A, s.b, s.c, r, *W);
    const std::optional<MatrixXd> P0 = KypRiccati(s.A, s.b, s.c, r, q * MatrixXd::Identity(n, n));
    ASSERT_TRUE(P0.has_value()) << trial;
    if (!P) continue;  // the condition failed between grid points: the caller falls back
    auto kyp = [&](const MatrixXd& X) {
      MatrixXd M(n + 1, n + 1);
      const VectorXd w = X * s.b + s.c;
      M << -(s.A.transpose() * X + X * s.A), -w, -w.transpose(), r;
      return M;
    };
    const MatrixXd M = kyp(*P), M0 = kyp(*P0);
    ASSERT_TRUE(CheckPositiveDefinite(M, 0.0).positive_definite) << trial;
    const double logdet =
        2.0 * Eigen::LLT<MatrixXd>(M).matrixL().toDenseMatrix().diagonal().array().log().sum();
    const double logdet0 =
        2.0 * Eigen::LLT<MatrixXd>(M0).matrixL().toDenseMatrix().diagonal().array().log().sum();
    EXPECT_GE(logdet, logdet0 - 1e-6) << trial;
    shaped += logdet > logdet0 + 1.0;
  }
  EXPECT_GE(shaped, 12);  // a clearly better centre on most random systems (18 of 20 here)
}

}  // namespace
}  // namespace adrcert
