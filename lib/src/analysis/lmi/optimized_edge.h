#pragma once
// Internal: the SDP of the optimized certificate's edge (docs/theory.md §7, the one-SDP set
// of certified_edge.cc): in the coordinates û = ω⁻²ũ the certificate condition is affine in
// (P̄c, P̄o, λ = ω⁻¹), so the edge ω_c = 1/λ* is one SDP. Not installed.

#include <Eigen/Core>

#include "analysis/lmi/blocks.h"
#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// minimize ρ (λ = ρ/ω0) over the upper triangles of P'c (2n) and P'o (3n), then ρ, subject to
/// G(P') + 2(ρ/ω0)γ'E ≻ 0 with a margin, P'c ≻ 0, P'o ≻ 0 and ρ > ρ_min, in coordinates
/// x' = Σx (Σ = diag(σ), one scalar σ_u on the ũ block so that it stays a multiple of I):
/// A' = ΣÂ0Σ⁻¹, P' = Σ⁻¹P̂Σ⁻¹, γ' = 1/σ_u².
class OptimizedEdgeLmi {
 public:
  /// A0: Â0 (the ω-free dynamics at ω0, 6n × 6n); Et: E's diagonal (1/T_i on the ũ block).
  OptimizedEdgeLmi(int n, Eigen::MatrixXd A0, Eigen::VectorXd Et, double omega0, double rho_min);
  /// The variables: vars().size() entries, then ρ.
  [[nodiscard]] int variables() const { return static_cast<int>(vars_.size()) + 1; }
  [[nodiscard]] const SymmetricEntries& vars() const { return vars_; }
  [[nodiscard]] SdpProblem Build(const Eigen::VectorXd& sigma) const;
  /// y of P̂ (the 5n × 5n block diag(P̄c, P̄o)) and ρ, in the coordinates of sigma.
  [[nodiscard]] Eigen::VectorXd ToY(const Eigen::MatrixXd& Ph, double rho,
                                    const Eigen::VectorXd& sigma) const;
  /// P̂ of y, back in the original coordinates.
  [[nodiscard]] Eigen::MatrixXd ToPhat(const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& sigma) const;

 private:
  int n_;
  Eigen::MatrixXd A0_;
  Eigen::VectorXd Et_;
  double omega0_, rho_min_;
  SymmetricEntries vars_;
};

}  // namespace adrcert::internal
