#pragma once
// Internal: the affine parametrization of the block-diagonal certificate LMI of docs/theory.md §7
// that the certificate search works in. Not installed.
//
// P = diag(P̄c, P̄o, γI) ranges over an affine family in the entries y of P̂c, P̂o in
// coordinates P = F⁻¹P̂F⁻¹, Q = F⁻¹Q̂F⁻¹ (F diagonal, chosen around a reference point so that
// the reference's Q̂ has unit diagonal), with a weighted trace of P̂ fixed (which eliminates
// γ̂): Q̂(y) = q0 + Σ y_k Qk, P̂(y) = p0 + Σ y_k Pk, Q(P) = −(P A_s + A_sᵀ P)/ω.

#include <Eigen/Core>
#include <optional>
#include <utility>
#include <vector>

#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// log det M for symmetric positive definite M (Cholesky), and optionally M⁻¹; empty
/// when the factorization fails.
std::optional<double> LogDetPositiveDefinite(const Eigen::MatrixXd& M, Eigen::MatrixXd* inverse);

/// Up to this many axes the method of centers' derivatives are the dense products over the
/// basis and phase one's SDP has dense blocks; beyond it both use the basis's rank-four
/// structure (CenterDerivatives, PhaseOneProblem's low-rank terms). The same sums in another
/// order: the 1- and 2-axis answers stay those computed with the dense products.
inline constexpr int kMaxAxesDenseDerivatives = 2;

class BlockLmi {
 public:
  explicit BlockLmi(int n);

  /// A_s(ω) and ω of the point searched. The basis (Qk, Pk, q0, p0) and what is built on it
  /// (CenterDerivatives, PhaseOneProblem) take them at the next Recenter.
  void SetDynamics(Eigen::MatrixXd As, double omega);
  /// New coordinates F and normalization weights around P_ref ≻ 0.
  void Recenter(const Eigen::MatrixXd& P_ref);

  [[nodiscard]] Eigen::VectorXd ToY(const Eigen::MatrixXd& P) const;
  [[nodiscard]] Eigen::MatrixXd PHat(const Eigen::VectorXd& y) const;
  [[nodiscard]] Eigen::MatrixXd QHat(const Eigen::VectorXd& y) const;
  /// P in original coordinates.
  [[nodiscard]] Eigen::MatrixXd ToP(const Eigen::VectorXd& y) const;
  /// μ(P) = λ_min(Q(P), P) for P ≻ 0 (scale- and coordinate-free).
  [[nodiscard]] double MarginOf(const Eigen::MatrixXd& P) const;
  /// The gradient g and the Hessian H = −∇²ψ of the analytic-center barrier
  /// ψ(y) = log det(Q̂ − cP̂) + log det P̂ at a point where W = (Q̂ − cP̂)⁻¹ and V = P̂⁻¹:
  /// g_k = tr(W(Q_k − cP_k)) + tr(V P_k), H_kl = tr(W L_k W L_l) + tr(V P_k V P_l) with
  /// L_k = Q_k − cP_k. Each L_k is the image of one or two unit entries of P̂ (plus, for a
  /// diagonal entry, the multiple α_k of the ũ block that the normalization ties to it), and
  /// the image of e_p e_qᵀ + e_q e_pᵀ is e_p d_qᵀ + d_q e_pᵀ + (p ↔ q) with
  /// D = −Âᵀ/ω − (c/2)I, so every trace is a sum of products of entries of W, WD, DᵀWD (and
  /// V): O(N³ + m²) work instead of the O(m N³ + m² N²) of the dense products.
  void CenterDerivatives(const Eigen::MatrixXd& W, const Eigen::MatrixXd& V, double c,
                         Eigen::VectorXd& g, Eigen::MatrixXd& H) const;
  /// Phase one's SDP in x = [y; s]: maximize s (minimize −s) subject to Q̂(y) − sR ≻ 0 and
  /// P̂(y) ≻ 0, for a fixed R ≻ 0 (beyond kMaxAxesDenseDerivatives axes with the blocks'
  /// low-rank form as well).
  [[nodiscard]] SdpProblem PhaseOneProblem(const Eigen::MatrixXd& R) const;

  [[nodiscard]] int variables() const { return m_; }
  [[nodiscard]] int dimension() const { return N_; }
  [[nodiscard]] const std::vector<Eigen::MatrixXd>& Qk() const { return Qk_; }
  [[nodiscard]] const std::vector<Eigen::MatrixXd>& Pk() const { return Pk_; }

 private:
  int n_, N_, m_;
  std::vector<std::pair<int, int>> vars_;  // (i, j), i ≤ j: entries of P̂c and P̂o
  double omega_ = 0.0;
  Eigen::MatrixXd A_;  // A_s(ω)
  Eigen::MatrixXd Ah_;         // F⁻¹A_sF, the dynamics in the current coordinates
  double omega_basis_ = 0.0;   // ω at the last Recenter (the basis's)
  Eigen::MatrixXd U0_;         // the image −(E_ũ Â + Âᵀ E_ũ)/ω of the ũ block E_ũ
  std::vector<double> alpha_;  // P_k = S_k − α_k E_ũ (α_k = 0 off the diagonal)
  Eigen::VectorXd f_;  // current congruence diagonal
  Eigen::VectorXd w_;  // normalization weights
  Eigen::MatrixXd q0_, p0_;
  std::vector<Eigen::MatrixXd> Qk_, Pk_;
};

}  // namespace adrcert::internal
