#pragma once
// An independent 50-digit stability decision for the campaign of verified_stability_test.cc:
// the characteristic polynomial of a double matrix in 50-digit binary floating point
// (Boost.Multiprecision cpp_bin_float_50) by a stabilized elimination to Hessenberg form and
// Hyman's recurrence, then the Routh array. Shares no code with the library's verifier
// (Lyapunov inertia in double precision).

#include <Eigen/Core>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <utility>
#include <vector>

namespace adrcert::testing {

using F50 = boost::multiprecision::cpp_bin_float_50;

enum class Routh { kStable, kUnstable, kUndecided };

/// Coefficients, ascending powers, of det(λI − A) for a matrix of any precision F: Gaussian
/// similarity with partial pivoting to upper Hessenberg form, then Hyman's recurrence.
template <class F>
std::vector<F> CharPolyAscending(std::vector<std::vector<F>> A) {
  const int N = static_cast<int>(A.size());
  for (int k = 1; k < N - 1; ++k) {
    int piv = k;
    for (int i = k + 1; i < N; ++i)
      if (abs(A[i][k - 1]) > abs(A[piv][k - 1])) piv = i;
    if (A[piv][k - 1] == 0) continue;
    if (piv != k) {
      std::swap(A[piv], A[k]);
      for (int i = 0; i < N; ++i) std::swap(A[i][piv], A[i][k]);
    }
    for (int i = k + 1; i < N; ++i) {
      const F m = A[i][k - 1] / A[k][k - 1];
      if (m == 0) continue;
      for (int j = 0; j < N; ++j) A[i][j] -= m * A[k][j];
      for (int j = 0; j < N; ++j) A[j][k] += m * A[j][i];
    }
  }
  // p_k(λ) = (λ − h_kk) p_{k−1} − Σ_{i<k} h_ik (Π_{j=i+1}^{k} h_{j,j−1}) p_{i−1}.
  std::vector<std::vector<F>> p(N + 1);
  p[0] = {F(1)};
  for (int k = 1; k <= N; ++k) {
    std::vector<F> q(k + 1, F(0));
    for (int d = 0; d < k; ++d) {
      q[d + 1] += p[k - 1][d];
      q[d] -= A[k - 1][k - 1] * p[k - 1][d];
    }
    F prod = 1;
    for (int i = k - 1; i >= 1; --i) {
      prod *= A[i][i - 1];
      const F f = A[i - 1][k - 1] * prod;
      for (std::size_t d = 0; d < p[i - 1].size(); ++d) q[d] -= f * p[i - 1][d];
    }
    p[k] = std::move(q);
  }
  return p[N];
}

/// Coefficients c[0..N] of det(λI − A) = λ^N + c[1]λ^{N−1} + … + c[N].
inline std::vector<F50> CharPoly50(const Eigen::MatrixXd& A0) {
  const int N = static_cast<int>(A0.rows());
  std::vector<std::vector<F50>> A(N, std::vector<F50>(N));
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) A[i][j] = A0(i, j);  // exact conversion
  const std::vector<F50> asc = CharPolyAscending(std::move(A));
  std::vector<F50> c(N + 1);
  for (int d = 0; d <= N; ++d) c[N - d] = asc[d];  // c[0] = 1 (leading)
  return c;
}

/// Routh array of λ^N + c1 λ^{N−1} + … + cN: stable iff every first-column entry is
/// positive; a first-column entry below 1e-35 of its row's magnitude is undecided.
inline Routh RouthDecision(const std::vector<F50>& c) {
  const int N = static_cast<int>(c.size()) - 1;
  // Scale λ = σμ with σ = |cN|^{1/N} so the coefficients are balanced (signs unchanged).
  F50 sigma = 1;
  if (c[N] != 0) sigma = pow(abs(c[N]), F50(1) / N);
  std::vector<F50> a(N + 1);
  for (int k = 0; k <= N; ++k) a[k] = c[k] / pow(sigma, k);
  // All roots in Re ≤ 0 makes every coefficient ≥ 0: a clearly negative one proves a root
  // with Re > 0.
  F50 amax = 0;
  for (const F50& x : a) amax = std::max(amax, F50(abs(x)));
  for (const F50& x : a)
    if (x < -F50(1e-35) * amax) return Routh::kUnstable;
  std::vector<F50> r0, r1;
  for (int k = 0; k <= N; k += 2) r0.push_back(a[k]);
  for (int k = 1; k <= N; k += 2) r1.push_back(a[k]);
  bool unstable = false;
  for (int row = 1; row <= N; ++row) {
    F50 big = 0;
    for (const F50& x : r1) big = std::max(big, F50(abs(x)));
    if (r1.empty() || big == 0) return Routh::kUndecided;
    if (abs(r1[0]) <= F50(1e-35) * big) return Routh::kUndecided;
    if (r1[0] < 0 || r0[0] < 0) unstable = true;
    std::vector<F50> r2;
    for (std::size_t j = 0; j + 1 < r0.size(); ++j) {
      const F50 next = j + 1 < r1.size() ? r1[j + 1] : F50(0);
      r2.push_back((r1[0] * r0[j + 1] - r0[0] * next) / r1[0]);
    }
    r0 = std::move(r1);
    r1 = std::move(r2);
  }
  return unstable ? Routh::kUnstable : Routh::kStable;
}

inline Routh Decide50(const Eigen::MatrixXd& A) { return RouthDecision(CharPoly50(A)); }

}  // namespace adrcert::testing
