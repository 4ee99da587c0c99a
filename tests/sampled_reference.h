#pragma once
// An independent extended-precision construction of the sampled loop's one-step map A_d
// (docs/theory.md §10) and its Schur decision, for the campaigns of
// sampled_proof_test.cc. Shares no code with the library: the plant's Van Loan matrix is
// exponentiated whole (4n×4n, not per axis) and unbalanced, by Taylor's series and
// squaring in 100-digit binary floating point (Boost.Multiprecision cpp_bin_float_100);
// B0⁻¹ by Gauss–Jordan elimination; the observer's Γw B0 F as the product it is; the
// characteristic polynomial by Hessenberg reduction and Hyman's recurrence (routh50.h); the decision
// by the Schur–Cohn recursion.

#include <Eigen/Core>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <utility>
#include <vector>

#include "routh50.h"

namespace adrcert::testing {

using F100 = boost::multiprecision::cpp_bin_float_100;
using Mat100 = std::vector<std::vector<F100>>;

inline Mat100 Zeros100(int r, int c) { return Mat100(r, std::vector<F100>(c, F100(0))); }

inline Mat100 Mul100(const Mat100& a, const Mat100& b) {
  const int r = static_cast<int>(a.size()), k = static_cast<int>(b.size()),
            c = static_cast<int>(b[0].size());
  Mat100 z = Zeros100(r, c);
  for (int i = 0; i < r; ++i)
    for (int l = 0; l < k; ++l) {
      if (a[i][l] == 0) continue;
      for (int j = 0; j < c; ++j) z[i][j] += a[i][l] * b[l][j];
    }
  return z;
}

/// exp(X) for a square X (unbalanced): X/2^s with ‖X/2^s‖∞ ≤ 1/2, 80 Taylor terms, squared.
inline Mat100 Exp100(const Mat100& X) {
  const int n = static_cast<int>(X.size());
  F100 norm = 0;
  for (const auto& row : X) {
    F100 s = 0;
    for (const F100& x : row) s += abs(x);
    if (s > norm) norm = s;
  }
  int s = 0;
  while (norm > F100(0.5)) {
    norm /= 2;
    ++s;
  }
  Mat100 Y = X;
  const F100 scale = pow(F100(2), -s);
  for (auto& row : Y)
    for (F100& y : row) y *= scale;
  Mat100 T = Zeros100(n, n), Z = Zeros100(n, n);
  for (int i = 0; i < n; ++i) T[i][i] = Z[i][i] = 1;
  for (int k = 1; k <= 80; ++k) {
    Z = Mul100(Z, Y);
    for (auto& row : Z)
      for (F100& z : row) z /= k;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) T[i][j] += Z[i][j];
  }
  for (int j = 0; j < s; ++j) T = Mul100(T, T);
  return T;
}

inline Mat100 Inverse100(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Mat100 M = Zeros100(n, 2 * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) M[i][j] = A(i, j);
    M[i][n + i] = 1;
  }
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (abs(M[i][k]) > abs(M[p][k])) p = i;
    std::swap(M[p], M[k]);
    const F100 piv = M[k][k];
    for (F100& x : M[k]) x /= piv;
    for (int i = 0; i < n; ++i) {
      if (i == k || M[i][k] == 0) continue;
      const F100 f = M[i][k];
      for (int j = 0; j < 2 * n; ++j) M[i][j] -= f * M[k][j];
    }
  }
  Mat100 inv = Zeros100(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) inv[i][j] = M[i][n + j];
  return inv;
}

/// The sampled loop's parameters, as the library's scenario gives them (doubles, exact).
struct Sampled100Case {
  Eigen::MatrixXd B, B_model;
  Eigen::VectorXd T, Kp, Kd, K1, K2, K3;
  bool wc = true;
  double h = 1e-3;
  bool zoh = true;
  bool delay = false;
  /// Exact values that override the doubles when given (non-empty; h_exact > 0): the loop at
  /// a real point of an ω or period cell, which no double represents.
  std::vector<F100> Kp_exact, Kd_exact, K1_exact, K2_exact, K3_exact;
  F100 h_exact = 0;
  /// The plant's friction slope per axis, x2' = B u − diag(δ) x2 (empty: none).
  Eigen::VectorXd friction;
};

/// The gain of axis i: the exact value when given, else the double.
inline F100 Gain100(const std::vector<F100>& exact, const Eigen::VectorXd& v, int i) {
  return exact.empty() ? F100(v[i]) : exact[static_cast<std::size_t>(i)];
}

/// A_d in 100 digits, state [x1; x2; u; ẑ1; ẑ2; ẑ3] (+ v_prev with the delay).
inline Mat100 SampledMatrix100(const Sampled100Case& c) {
  const int n = static_cast<int>(c.B.rows());
  const F100 h = c.h_exact > 0 ? c.h_exact : F100(c.h);
  // Plant with the held input a: d/dt [x1 x2 u a] = [0 I 0 0; 0 −diag(δ) B 0; 0 0 −T⁻¹ T⁻¹;
  // 0 0 0 0] (δ the friction slope, 0 without).
  Mat100 Mp = Zeros100(4 * n, 4 * n);
  for (int i = 0; i < n; ++i) {
    Mp[i][n + i] = h;
    if (c.friction.size() != 0) Mp[n + i][n + i] = -F100(c.friction[i]) * h;
    for (int j = 0; j < n; ++j) Mp[n + i][2 * n + j] = F100(c.B(i, j)) * h;
    Mp[2 * n + i][2 * n + i] = -h / F100(c.T[i]);
    Mp[2 * n + i][3 * n + i] = h / F100(c.T[i]);
  }
  const Mat100 Ep = Exp100(Mp);
  // Observers: ẑ⁺ = Φẑ + Γy y + Γw w per axis.
  Mat100 Phi = Zeros100(3 * n, 3 * n), Gy = Zeros100(3 * n, n), Gw = Zeros100(3 * n, n);
  for (int i = 0; i < n; ++i) {
    Mat100 M = Zeros100(5, 5);
    const F100 k1 = Gain100(c.K1_exact, c.K1, i), k2 = Gain100(c.K2_exact, c.K2, i),
               k3 = Gain100(c.K3_exact, c.K3, i);
    M[0][0] = -k1;
    M[0][1] = 1;
    M[1][0] = -k2;
    M[1][2] = 1;
    M[2][0] = -k3;
    M[0][3] = k1;
    M[1][3] = k2;
    M[2][3] = k3;
    M[1][4] = 1;
    Mat100 E;
    if (c.zoh) {
      for (auto& row : M)
        for (F100& x : row) x *= h;
      E = Exp100(M);
    } else {
      E = Zeros100(5, 5);
      for (int r = 0; r < 5; ++r)
        for (int q = 0; q < 5; ++q) E[r][q] = (r == q ? F100(1) : F100(0)) + h * M[r][q];
    }
    for (int r = 0; r < 3; ++r) {
      for (int q = 0; q < 3; ++q) Phi[r * n + i][q * n + i] = E[r][q];
      Gy[r * n + i][i] = E[r][3];
      Gw[r * n + i][i] = E[r][4];
    }
  }
  // F = B0⁻¹ K, K = [−Kp −Kd −c I].
  Mat100 K = Zeros100(n, 3 * n);
  for (int i = 0; i < n; ++i) {
    K[i][i] = -Gain100(c.Kp_exact, c.Kp, i);
    K[i][n + i] = -Gain100(c.Kd_exact, c.Kd, i);
    K[i][2 * n + i] = c.wc ? -1 : 0;
  }
  const Mat100 F = Mul100(Inverse100(c.B_model), K);
  Mat100 B0 = Zeros100(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) B0[i][j] = c.B_model(i, j);
  const Mat100 GwB0 = Mul100(Gw, B0);
  Mat100 Bdp = Zeros100(3 * n, n);
  for (int i = 0; i < 3 * n; ++i)
    for (int j = 0; j < n; ++j) Bdp[i][j] = Ep[i][3 * n + j];
  const int N = c.delay ? 7 * n : 6 * n;
  Mat100 A = Zeros100(N, N);
  for (int i = 0; i < 3 * n; ++i)
    for (int j = 0; j < 3 * n; ++j) {
      A[i][j] = Ep[i][j];
      A[3 * n + i][3 * n + j] = Phi[i][j];
    }
  for (int i = 0; i < 3 * n; ++i)
    for (int j = 0; j < n; ++j) A[3 * n + i][j] = Gy[i][j];
  if (c.delay) {
    for (int i = 0; i < 3 * n; ++i)
      for (int j = 0; j < n; ++j) {
        A[i][6 * n + j] = Bdp[i][j];
        A[3 * n + i][6 * n + j] = GwB0[i][j];
      }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 3 * n; ++j) A[6 * n + i][3 * n + j] = F[i][j];
  } else {
    const Mat100 BF = Mul100(Bdp, F), GF = Mul100(GwB0, F);
    for (int i = 0; i < 3 * n; ++i)
      for (int j = 0; j < 3 * n; ++j) {
        A[i][3 * n + j] = BF[i][j];
        A[3 * n + i][3 * n + j] += GF[i][j];
      }
  }
  return A;
}

enum class Schur100 { kStable, kUnstable, kUndecided };

/// Schur–Cohn: every root of p (ascending coefficients) inside the unit disk iff each
/// reflection coefficient k = p₀/p_N of the recursion p ← (p − k p*)/z has |k| < 1.
/// |1 − |k|| below 1e-40 is undecided (a root within rounding of the circle).
inline Schur100 SchurCohn100(std::vector<F100> p) {
  while (p.size() > 1) {
    const std::size_t N = p.size() - 1;
    if (p[N] == 0) return Schur100::kUndecided;
    const F100 k = p[0] / p[N];
    const F100 gap = 1 - abs(k);
    if (abs(gap) < F100(1e-40)) return Schur100::kUndecided;
    if (gap < 0) return Schur100::kUnstable;
    std::vector<F100> q(N);
    for (std::size_t d = 1; d <= N; ++d) q[d - 1] = p[d] - k * p[N - d];
    p = std::move(q);
  }
  return Schur100::kStable;
}

inline Schur100 DecideSampled100(const Sampled100Case& c) {
  return SchurCohn100(CharPolyAscending(SampledMatrix100(c)));
}

}  // namespace adrcert::testing
