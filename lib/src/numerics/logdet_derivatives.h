#pragma once
// Internal: first and second derivatives of log det F(y), F(y) = F0 + Σ_k y_k F_k, for the
// barrier method of numerics/sdp/barrier.cc (dense blocks). The certificate search
// (analysis/certificate_search.cc) keeps its explicit-inverse products: for its 6×6 to 24×24
// blocks they measured faster than the stacked triangular solves. Not installed.

#include <Eigen/Core>

namespace adrcert::internal {

/// At F = F(y) ≻ 0, with the F_k stacked as [F_1 … F_K] (N × N·K, symmetric blocks): adds
/// g_scale·tr(F⁻¹F_k) to g_k and h_scale·tr(F⁻¹F_k F⁻¹F_l) to H_kl, i.e. ∂_k log det F and
/// −∂_k∂_l log det F. With W_k = L⁻¹F_kL⁻ᵀ (F = LLᵀ, W_k symmetric) every W_k comes from two
/// triangular solves with the whole stack and H from one Gram product of the vec(W_k):
/// O(K N³ + K² N²) flops in three BLAS-3 calls instead of K² small products. `work` is reused
/// between calls; `logdet` (optional) receives log det F and `factor` (optional) the Cholesky
/// factor L in its lower triangle. Returns false (g, H untouched) when F is not positive
/// definite.
bool AddLogDetDerivatives(const Eigen::MatrixXd& F, const Eigen::MatrixXd& stack, double g_scale,
                          double h_scale, Eigen::VectorXd& g, Eigen::MatrixXd& H,
                          Eigen::MatrixXd& work, double* logdet = nullptr,
                          Eigen::MatrixXd* factor = nullptr);

}  // namespace adrcert::internal
