#include "numerics/common_lyapunov_refutation.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace adrcert::internal {

using Eigen::MatrixXd;

namespace {

// The margin of a trusted determinant sign, relative to ‖Aᵢ‖‖Aⱼ‖ (Frobenius norms). The
// rounding of the product is at most γ_N‖Aᵢ‖‖Aⱼ‖ (γ_N = Nε/(1 − Nε) ≈ 5e-15 at N = 48), that of
// the vertex matrices and their balancing a few ε relative: the margin is 200 times that.
constexpr double kSignMargin = 1e-12;

// The sign of det(M − xI), 0 unless it is settled: by LU with partial pivoting, trusted only
// when σ_min(M − xI) > `margin` (then no perturbation of M smaller than the margin makes
// M − xI singular, so none changes the sign; LU's own backward error is far below it).
int DeterminantSign(const MatrixXd& M, double x, double margin) {
  const Eigen::Index n = M.rows();
  const MatrixXd S = M - x * MatrixXd::Identity(n, n);
  const Eigen::JacobiSVD<MatrixXd> svd(S);
  if (!(svd.singularValues().minCoeff() > margin)) return 0;
  const Eigen::PartialPivLU<MatrixXd> lu(S);
  int sign = lu.permutationP().determinant() > 0 ? 1 : -1;
  const auto d = lu.matrixLU().diagonal();
  for (Eigen::Index k = 0; k < n; ++k) {
    if (!(d[k] != 0.0) || !std::isfinite(d[k])) return 0;
    if (d[k] < 0.0) sign = -sign;
  }
  return sign;
}

// A negative real eigenvalue of M = AᵢAⱼ (scale = ‖Aᵢ‖‖Aⱼ‖) shown by a sign change of the
// characteristic polynomial: the computed eigenvalues only say where to look.
std::optional<CommonLyapunovRefutation> NegativeRealEigenvalue(const MatrixXd& M, double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale) || !M.allFinite()) return std::nullopt;
  const Eigen::EigenSolver<MatrixXd> es(M, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) return std::nullopt;
  const auto& ev = es.eigenvalues();
  const double margin = kSignMargin * scale;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    const double lambda = ev[k].real();
    if (ev[k].imag() != 0.0 || !(lambda < 0.0)) continue;
    double gap = std::numeric_limits<double>::infinity();
    for (Eigen::Index l = 0; l < ev.size(); ++l)
      if (l != k) gap = std::min(gap, std::abs(ev[l] - ev[k]));
    const double h = 0.5 * std::min(gap, -lambda);  // [λ − h, λ + h] ⊂ (−∞, 0)
    if (!(h > 0.0)) continue;
    const int lo = DeterminantSign(M, lambda - h, margin);
    const int hi = DeterminantSign(M, lambda + h, margin);
    if (lo != 0 && hi != 0 && lo != hi)
      return CommonLyapunovRefutation{0, 0, lambda, lambda - h, lambda + h};
  }
  return std::nullopt;
}

}  // namespace

std::optional<CommonLyapunovRefutation> RefuteCommonQuadraticLyapunov(
    const std::vector<MatrixXd>& A) {
  const int m = static_cast<int>(A.size());
  const bool all_pairs = m <= 8;
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      const int diff = i ^ j;
      if (!all_pairs && (diff & (diff - 1)) != 0) continue;  // not an edge of the box
      if (std::optional<CommonLyapunovRefutation> r =
              NegativeRealEigenvalue(A[i] * A[j], A[i].norm() * A[j].norm())) {
        r->i = i;
        r->j = j;
        return r;
      }
    }
  return std::nullopt;
}

}  // namespace adrcert::internal
