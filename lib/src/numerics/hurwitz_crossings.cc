#include "hurwitz_crossings.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "adrcert/numerics/spectral.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd BialternateSum(const MatrixXd& A) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = n * (n - 1) / 2;
  MatrixXd out(m, m);
  Eigen::Index col = 0;
  for (Eigen::Index p = 1; p < n; ++p)
    for (Eigen::Index q = 0; q < p; ++q, ++col) {
      // L(X) = AX + XAᵀ for X = e_p e_qᵀ − e_q e_pᵀ: AX has column p of A in column q and
      // minus column q of A in column p; XAᵀ = e_p(Ae_q)ᵀ − e_q(Ae_p)ᵀ the same in rows.
      MatrixXd L = MatrixXd::Zero(n, n);
      L.col(q) += A.col(p);
      L.col(p) -= A.col(q);
      L.row(p) += A.col(q).transpose();
      L.row(q) -= A.col(p).transpose();
      Eigen::Index row = 0;
      for (Eigen::Index r = 1; r < n; ++r)
        for (Eigen::Index s = 0; s < r; ++s, ++row) out(row, col) = L(r, s);
    }
  return out;
}

namespace {
// Real μ in (lo, hi) with (G0 + μG1)v = 0: G0 v = −μ G1 v. From the real QZ form directly
// (Eigen's GeneralizedEigenSolver asserts instead of reporting a QZ that did not converge):
// its 1×1 diagonal blocks are the real eigenvalues α/β, its 2×2 blocks complex pairs.
bool AppendRealRoots(const MatrixXd& G0, const MatrixXd& G1, double lo, double hi,
                     std::vector<double>& out) {
  if (G0.size() == 0) return true;
  if (!G0.allFinite() || !G1.allFinite()) return false;
  Eigen::RealQZ<MatrixXd> qz(G0, G1, /*computeQZ=*/false);
  if (qz.info() != Eigen::Success) return false;
  const MatrixXd& S = qz.matrixS();
  const MatrixXd& T = qz.matrixT();
  const Eigen::Index n = S.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (i + 1 < n && S(i + 1, i) != 0.0) {
      // A 2×2 block: det(S − λT) = aλ² − bλ + c (T upper triangular); its roots are kept
      // when real to 1e-8 of their modulus (a double root split by rounding).
      const double s11 = S(i, i), s12 = S(i, i + 1), s21 = S(i + 1, i), s22 = S(i + 1, i + 1);
      const double t11 = T(i, i), t12 = T(i, i + 1), t22 = T(i + 1, i + 1);
      const std::complex<double> a = t11 * t22, b = s11 * t22 + s22 * t11 - t12 * s21,
                                 c = s11 * s22 - s12 * s21;
      if (a != 0.0) {
        const std::complex<double> d = std::sqrt(b * b - 4.0 * a * c);
        for (const std::complex<double> lambda : {(b + d) / (2.0 * a), (b - d) / (2.0 * a)}) {
          const std::complex<double> mu = -lambda;
          if (std::isfinite(mu.real()) && std::abs(mu.imag()) <= 1e-8 * std::abs(mu) &&
              mu.real() > lo && mu.real() < hi)
            out.push_back(mu.real());
        }
      }
      ++i;
      continue;
    }
    const double beta = T(i, i);
    if (beta == 0.0) continue;
    const double mu = -S(i, i) / beta;
    if (std::isfinite(mu) && mu > lo && mu < hi) out.push_back(mu);
  }
  return true;
}
}  // namespace

std::optional<std::vector<double>> HurwitzCrossingCandidates(const MatrixXd& A0,
                                                             const MatrixXd& A1, double mu_lo,
                                                             double mu_hi) {
  std::vector<double> out;
  if (!AppendRealRoots(A0, A1, mu_lo, mu_hi, out) ||
      !AppendRealRoots(BialternateSum(A0), BialternateSum(A1), mu_lo, mu_hi, out))
    return std::nullopt;
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<bool> RouthHurwitzStable(const MatrixXd& A) {
  const Eigen::Index n = A.rows();
  const double norm = A.norm();
  if (n == 0 || !A.allFinite() || !(norm > 0.0)) return std::nullopt;
  // A/‖A‖ (the same stability), balanced, in Hessenberg form.
  const MatrixXd H = Eigen::HessenbergDecomposition<MatrixXd>(Balance(A / norm)).matrixH();
  // Every value carries its magnitude — the sum of the moduli of the terms it was computed
  // from — so that cancellation is seen: an entry below 1e-9 of its magnitude is round-off.
  // La Budde: p_k(x) = det(xI − H_k) for the leading k×k block,
  //   p_k = (x − h_kk) p_{k−1} − Σ_{i<k} h_ik (Π_{i<j≤k} h_{j,j−1}) p_{i−1}   (1-based),
  // column k of pv (pm: magnitudes) holding p_k's coefficients, lowest degree first.
  MatrixXd pv = MatrixXd::Zero(n + 1, n + 1), pm = MatrixXd::Zero(n + 1, n + 1);
  pv(0, 0) = pm(0, 0) = 1.0;
  for (Eigen::Index k = 1; k <= n; ++k) {
    const double h = H(k - 1, k - 1);
    for (Eigen::Index j = 0; j < k; ++j) {
      pv(j + 1, k) += pv(j, k - 1);
      pm(j + 1, k) += pm(j, k - 1);
      pv(j, k) -= h * pv(j, k - 1);
      pm(j, k) += std::abs(h) * pm(j, k - 1);
    }
    double prod = 1.0;
    for (Eigen::Index i = k - 1; i >= 1; --i) {
      prod *= H(i, i - 1);
      const double w = H(i - 1, k - 1) * prod;
      for (Eigen::Index j = 0; j < i; ++j) {
        pv(j, k) -= w * pv(j, i - 1);
        pm(j, k) += std::abs(w) * pm(j, i - 1);
      }
    }
  }
  // Routh array: rows of alternate coefficients of p_n (monic) from the top degree down; A is
  // Hurwitz iff every first-column entry is positive. Rows r0 (the one above) and r1 with
  // their magnitudes, `len` entries each.
  const Eigen::Index w = n / 2 + 1;
  VectorXd r0v = VectorXd::Zero(w), r0m = VectorXd::Zero(w), r1v = VectorXd::Zero(w),
           r1m = VectorXd::Zero(w), nv(w), nm(w);
  Eigen::Index len0 = 0, len1 = 0;
  for (Eigen::Index j = n; j >= 0; j -= 2, ++len0) r0v[len0] = pv(j, n), r0m[len0] = pm(j, n);
  for (Eigen::Index j = n - 1; j >= 0; j -= 2, ++len1) r1v[len1] = pv(j, n), r1m[len1] = pm(j, n);
  for (Eigen::Index row = 1; row <= n; ++row) {
    if (len1 == 0 || !std::isfinite(r1v[0]) || !(std::abs(r1v[0]) > 1e-9 * r1m[0]))
      return std::nullopt;
    if (r1v[0] < 0.0) return false;
    const double ratio = r0v[0] / r1v[0];
    // |ratio| carries the relative errors of r0[0] and r1[0] into the product.
    const double rel = r0m[0] / std::abs(r0v[0]) + r1m[0] / std::abs(r1v[0]);
    const Eigen::Index len = len0 - 1;
    for (Eigen::Index j = 0; j < len; ++j) {
      const bool has = j + 1 < len1;
      const double below = has ? r1v[j + 1] : 0.0, below_m = has ? r1m[j + 1] : 0.0;
      nv[j] = r0v[j + 1] - ratio * below;
      nm[j] = r0m[j + 1] + std::abs(ratio) * (below_m + std::abs(below) * rel);
    }
    r0v.swap(r1v);
    r0m.swap(r1m);
    r1v.swap(nv);
    r1m.swap(nm);
    len0 = len1;
    len1 = len;
  }
  return true;
}

}  // namespace adrcert::internal
