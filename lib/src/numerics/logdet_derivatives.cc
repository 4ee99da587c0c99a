#include "logdet_derivatives.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace adrcert::internal {

using Eigen::MatrixXd;

bool AddLogDetDerivatives(const MatrixXd& F, const MatrixXd& stack, double g_scale, double h_scale,
                          Eigen::VectorXd& g, MatrixXd& H, MatrixXd& work, double* logdet,
                          MatrixXd* factor) {
  const Eigen::Index n = F.rows();
  const Eigen::Index K = stack.cols() / n;
  const Eigen::LLT<MatrixXd> llt(F);
  if (llt.info() != Eigen::Success) return false;
  const auto L = llt.matrixL();
  if (logdet) {
    double ld = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double d = llt.matrixLLT()(i, i);
      if (!(d > 0.0)) return false;
      ld += 2.0 * std::log(d);
    }
    *logdet = ld;
  }
  MatrixXd X = L.solve(stack);  // [L⁻¹F_1 …]
  work.resize(n, n * K);
  for (Eigen::Index k = 0; k < K; ++k)
    work.middleCols(k * n, n) = X.middleCols(k * n, n).transpose();
  L.solveInPlace(work);  // [W_1 … W_K]
  const auto Wm = work.reshaped(n * n, K);
  if (n * n * K < 4096)
    H.noalias() += h_scale * Wm.transpose().lazyProduct(Wm);  // small: no GEMM packing
  else
    H.noalias() += h_scale * (Wm.transpose() * Wm);
  for (Eigen::Index k = 0; k < K; ++k) g[k] += g_scale * work.middleCols(k * n, n).trace();
  if (factor) *factor = llt.matrixLLT();
  return true;
}

}  // namespace adrcert::internal
