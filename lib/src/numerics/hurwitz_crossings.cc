#include "hurwitz_crossings.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "adrcert/numerics/spectral.h"

namespace adrcert::internal {

using Eigen::MatrixXd;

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
// Real μ in (lo, hi) with (G0 + μG1)v = 0: G0 v = −μ G1 v.
void AppendRealRoots(const MatrixXd& G0, const MatrixXd& G1, double lo, double hi,
                     std::vector<double>& out) {
  Eigen::GeneralizedEigenSolver<MatrixXd> ges(G0, G1, false);
  if (ges.info() != Eigen::Success) return;
  const auto& alpha = ges.alphas();
  const auto& beta = ges.betas();
  for (Eigen::Index i = 0; i < alpha.size(); ++i) {
    if (beta[i] == 0.0) continue;
    const std::complex<double> mu = -alpha[i] / beta[i];
    if (!std::isfinite(mu.real()) || std::abs(mu.imag()) > 1e-8 * std::abs(mu)) continue;
    if (mu.real() > lo && mu.real() < hi) out.push_back(mu.real());
  }
}
}  // namespace

std::vector<double> HurwitzCrossingCandidates(const MatrixXd& A0, const MatrixXd& A1, double mu_lo,
                                              double mu_hi) {
  std::vector<double> out;
  AppendRealRoots(A0, A1, mu_lo, mu_hi, out);
  AppendRealRoots(BialternateSum(A0), BialternateSum(A1), mu_lo, mu_hi, out);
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
  struct Poly {
    std::vector<double> v, m;  // coefficients (lowest degree first) and their magnitudes
  };
  // La Budde: p_k(x) = det(xI − H_k) for the leading k×k block,
  //   p_k = (x − h_kk) p_{k−1} − Σ_{i<k} h_ik (Π_{i<j≤k} h_{j,j−1}) p_{i−1}   (1-based).
  std::vector<Poly> p(static_cast<std::size_t>(n) + 1);
  p[0] = {{1.0}, {1.0}};
  for (Eigen::Index k = 1; k <= n; ++k) {
    Poly pk{std::vector<double>(static_cast<std::size_t>(k) + 1, 0.0),
            std::vector<double>(static_cast<std::size_t>(k) + 1, 0.0)};
    const Poly& prev = p[static_cast<std::size_t>(k) - 1];
    const double h = H(k - 1, k - 1);
    for (std::size_t j = 0; j < prev.v.size(); ++j) {
      pk.v[j + 1] += prev.v[j];
      pk.m[j + 1] += prev.m[j];
      pk.v[j] -= h * prev.v[j];
      pk.m[j] += std::abs(h) * prev.m[j];
    }
    double prod = 1.0;
    for (Eigen::Index i = k - 1; i >= 1; --i) {
      prod *= H(i, i - 1);
      const double w = H(i - 1, k - 1) * prod;
      const Poly& q = p[static_cast<std::size_t>(i) - 1];
      for (std::size_t j = 0; j < q.v.size(); ++j) {
        pk.v[j] -= w * q.v[j];
        pk.m[j] += std::abs(w) * q.m[j];
      }
    }
    p[static_cast<std::size_t>(k)] = std::move(pk);
  }
  const Poly& a = p[static_cast<std::size_t>(n)];  // monic
  // Routh array: rows of alternate coefficients from the top degree down; A is Hurwitz iff
  // every first-column entry is positive.
  Poly r0, r1;
  for (Eigen::Index j = n; j >= 0; j -= 2) {
    r0.v.push_back(a.v[static_cast<std::size_t>(j)]);
    r0.m.push_back(a.m[static_cast<std::size_t>(j)]);
  }
  for (Eigen::Index j = n - 1; j >= 0; j -= 2) {
    r1.v.push_back(a.v[static_cast<std::size_t>(j)]);
    r1.m.push_back(a.m[static_cast<std::size_t>(j)]);
  }
  for (Eigen::Index row = 1; row <= n; ++row) {
    if (r1.v.empty() || !std::isfinite(r1.v[0]) || !(std::abs(r1.v[0]) > 1e-9 * r1.m[0]))
      return std::nullopt;
    if (r1.v[0] < 0.0) return false;
    Poly next;
    const double ratio = r0.v[0] / r1.v[0];
    for (std::size_t j = 0; j + 1 < r0.v.size(); ++j) {
      const bool has = j + 1 < r1.v.size();
      const double below = has ? r1.v[j + 1] : 0.0, below_m = has ? r1.m[j + 1] : 0.0;
      next.v.push_back(r0.v[j + 1] - ratio * below);
      // |ratio| carries the relative errors of r0[0] and r1[0] into the product.
      const double rel = r0.m[0] / std::abs(r0.v[0]) + r1.m[0] / std::abs(r1.v[0]);
      next.m.push_back(r0.m[j + 1] + std::abs(ratio) * (below_m + std::abs(below) * rel));
    }
    r0 = std::move(r1);
    r1 = std::move(next);
  }
  return true;
}

}  // namespace adrcert::internal
