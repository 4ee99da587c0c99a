#include "hurwitz_crossings.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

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

}  // namespace adrcert::internal
