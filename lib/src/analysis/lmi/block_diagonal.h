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

class BlockLmi {
 public:
  explicit BlockLmi(int n);

  /// A_s(ω) and ω of the point searched.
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
  /// Phase one's SDP in x = [y; s]: maximize s (minimize −s) subject to Q̂(y) − sR ≻ 0 and
  /// P̂(y) ≻ 0, for a fixed R ≻ 0.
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
  Eigen::VectorXd f_;  // current congruence diagonal
  Eigen::VectorXd w_;  // normalization weights
  Eigen::MatrixXd q0_, p0_;
  std::vector<Eigen::MatrixXd> Qk_, Pk_;
};

}  // namespace adrcert::internal
