// The pencil condition of numerics/common_lyapunov_refutation.h: a negative real eigenvalue of
// AᵢAⱼ rules out a common quadratic Lyapunov function (docs/theory.md §11).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>
#include <vector>

#include "adrcert/adrcert.h"
#include "adrcert/numerics/spectral.h"
#include "analysis/robust_coordinates.h"
#include "numerics/common_lyapunov_refutation.h"
#include "routh50.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using internal::RefuteCommonQuadraticLyapunov;

// The classical switched pair of slow spirals turned by 90° (each Hurwitz, no common V):
// A₁ = [−0.1 1; −10 −0.1], A₂ = [−0.1 10; −1 −0.1]. A₁A₂ = [−0.99 −1.1; 1.1 −99.99] has trace
// −100.98 and determinant 0.99·99.99 + 1.21 = 100.2001, so its eigenvalues are the real roots
// (−100.98 ± √(100.98² − 4·100.2001))/2, both negative.
TEST(CommonLyapunov, TheTurnedSpiralPairHasNoCommonV) {
  MatrixXd A1(2, 2), A2(2, 2);
  A1 << -0.1, 1.0, -10.0, -0.1;
  A2 << -0.1, 10.0, -1.0, -0.1;
  const auto r = RefuteCommonQuadraticLyapunov({A1, A2});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->i, 0);
  EXPECT_EQ(r->j, 1);
  const double tr = -100.98, det = 0.99 * 99.99 + 1.21;
  const double disc = std::sqrt(tr * tr - 4.0 * det);
  const double e1 = 0.5 * (tr + disc), e2 = 0.5 * (tr - disc);
  EXPECT_TRUE(std::abs(r->eigenvalue - e1) < 1e-9 * std::abs(e1) ||
              std::abs(r->eigenvalue - e2) < 1e-9 * std::abs(e2))
      << r->eigenvalue << " vs " << e1 << ", " << e2;
  EXPECT_LT(r->lo, r->eigenvalue);
  EXPECT_LT(r->eigenvalue, r->hi);
  EXPECT_LT(r->hi, 0.0);
  // Turned by less, the pair has a common V (P = I certifies both once the spirals are round).
  A1 << -0.1, 1.0, -1.0, -0.1;
  EXPECT_FALSE(RefuteCommonQuadraticLyapunov({A1, A1.transpose()}).has_value());
}

// A random SPD matrix with condition number up to 10^decades.
MatrixXd RandomSpd(int N, double decades, std::mt19937& rng) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, decades);
  MatrixXd X(N, N);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) X(i, j) = g(rng);
  const Eigen::HouseholderQR<MatrixXd> qr(X);
  const MatrixXd Q = qr.householderQ();
  Eigen::VectorXd d(N);
  for (int i = 0; i < N; ++i) d[i] = std::pow(10.0, u(rng));
  return Q * d.asDiagonal() * Q.transpose();
}

// Sets built around a known common V never refuted: Aᵢ = P⁻¹(Sᵢ − Qᵢ) with Sᵢ skew and
// Qᵢ ≻ 0 gives AᵢᵀP + PAᵢ = −2Qᵢ ≺ 0 for one P. Qᵢ is nearly singular in some draws (one
// eigenvalue 1e-8 of the largest), where the set sits at the edge of having a common V.
TEST(CommonLyapunov, NeverRefutesASetThatHasOne) {
  std::mt19937 rng(20261225);
  std::normal_distribution<double> g;
  int checked = 0, pairs = 0;
  for (const int N : {2, 3, 6, 12, 24})
    for (const int m : {2, 3, 8, 16})
      for (int draw = 0; draw < 12; ++draw) {
        const MatrixXd P = RandomSpd(N, 4.0, rng);
        const MatrixXd Pinv = P.llt().solve(MatrixXd::Identity(N, N));
        std::vector<MatrixXd> A;
        for (int i = 0; i < m; ++i) {
          MatrixXd S(N, N);
          for (int a = 0; a < N; ++a)
            for (int b = 0; b < N; ++b) S(a, b) = 10.0 * g(rng);
          S = (S - S.transpose()).eval();
          MatrixXd Q = RandomSpd(N, draw % 3 == 0 ? 8.0 : 2.0, rng);
          A.push_back(Pinv * (S - Q));
        }
        ++checked;
        pairs += m <= 8 ? m * (m - 1) / 2 : m * 2;  // all pairs, or the edges of 16 (4 bits)
        const auto r = RefuteCommonQuadraticLyapunov(A);
        EXPECT_FALSE(r.has_value()) << "N " << N << " m " << m << " draw " << draw << ": pair "
                                    << r->i << ", " << r->j << " eigenvalue " << r->eigenvalue;
      }
  EXPECT_GE(checked, 240);
  std::printf("[pencil condition] %d sets with a common V (%d pairs), none refuted\n", checked,
              pairs);
}

// det(M − xI)'s sign for the 50-digit product M = AᵢAⱼ of the double matrices, from the
// 50-digit characteristic polynomial (routh50.h): no code shared with the LU of the library.
int DeterminantSign50(const MatrixXd& Ai, const MatrixXd& Aj, double x) {
  using testing::F50;
  const int N = static_cast<int>(Ai.rows());
  std::vector<std::vector<F50>> M(N, std::vector<F50>(N, F50(0)));
  for (int a = 0; a < N; ++a)
    for (int b = 0; b < N; ++b)
      for (int k = 0; k < N; ++k) M[a][b] += F50(Ai(a, k)) * F50(Aj(k, b));
  const std::vector<F50> c = testing::CharPolyAscending(M);  // det(λI − M)
  F50 p(0);
  for (int k = static_cast<int>(c.size()) - 1; k >= 0; --k) p = p * F50(x) + c[k];
  const int sign = p > 0 ? 1 : p < 0 ? -1 : 0;
  return N % 2 == 0 ? sign : -sign;  // det(M − xI) = (−1)^N det(xI − M)
}

// The coupled friction box of docs/benchmarks.md (B_scale [0.8, 1.25], friction slopes to 0.5)
// over ω: every refutation is confirmed at 50 digits (the characteristic polynomial changes
// sign across [lo, hi] ⊂ (−∞, 0)), and where the robust SDP certifies a common V (verified),
// no pair is refuted.
TEST(CommonLyapunov, RefutationsOfTheFrictionBoxHoldAtFiftyDigits) {
  const Scenario s = ParseScenario(R"({"plant": {"B": [[1.0, 0.3], [0.3, 0.8]], "T": [0.1, 0.1]},
    "gains": {"omega": 1.0, "kappa": 0.05},
    "disturbance": {"friction": {"fc": [0.05, 0.05], "ft": 10.0}},
    "uncertainty": {"B_scale": [0.8, 1.25]}})");
  const RobustBox box = RobustBoxOf(s);
  ScaledGains gains = s.gains;
  const internal::RobustCoordinates coords(box, internal::RobustCoordinates::Mode::kVertices);
  int refuted = 0, certified = 0;
  std::vector<double> omegas;
  for (double lw = -4.0; lw <= 1.8; lw += 0.2) omegas.push_back(std::pow(10.0, lw));
  for (const double w : {0.235, 0.24, 0.2452, 35.27, 35.27706, 35.27707, 35.2771, 35.3})
    omegas.push_back(w);
  for (const double w : omegas) {
    gains.omega = w;
    std::vector<MatrixXd> A;
    for (const RobustPoint& v : coords.Vertices())
      A.push_back(RobustLoopMatrix(box, ToPhysical(gains), v));
    // As the robust search asks it: balanced by the centre's scaling, time-normalized (a
    // similarity and a positive factor, which keep every sign of the condition).
    MatrixXd centre = MatrixXd::Zero(A[0].rows(), A[0].cols());
    for (const MatrixXd& Ai : A) centre += Ai / static_cast<double>(A.size());
    Eigen::VectorXd d;
    const MatrixXd cb = Balance(centre, &d);
    const double sigma = cb.eigenvalues().cwiseAbs().maxCoeff();
    for (MatrixXd& Ai : A) Ai = d.cwiseInverse().asDiagonal() * Ai * d.asDiagonal() / sigma;
    const auto r = RefuteCommonQuadraticLyapunov(A);
    RobustCertificateOptions o;
    o.maximize_decay = false;
    const bool cert = SearchRobustCertificate(box, ToPhysical(gains), o).certified();
    certified += cert;
    if (!r) continue;
    ++refuted;
    EXPECT_FALSE(cert) << "omega " << w;
    EXPECT_LT(r->lo, r->hi);
    EXPECT_LT(r->hi, 0.0);
    const int lo = DeterminantSign50(A[r->i], A[r->j], r->lo);
    const int hi = DeterminantSign50(A[r->i], A[r->j], r->hi);
    EXPECT_TRUE(lo != 0 && hi != 0 && lo != hi) << "omega " << w << ": signs " << lo << ", " << hi
                                                << " on [" << r->lo << ", " << r->hi << "]";
  }
  EXPECT_GE(refuted, 20);
  EXPECT_GE(certified, 10);
  std::printf("[pencil condition] friction box: %zu omegas, %d refuted (50 digits), %d certified\n",
              omegas.size(), refuted, certified);
}

}  // namespace
}  // namespace adrcert
