#pragma once
// Internal: the SDP of one axis's robust certified edge (docs/theory.md §11,
// robust_certified_edge.cc): one V for every vertex matrix Â_v of the box, with the lag term
// scaled out so that the edge is one SDP in (P5, ρ). Not installed.

#include <Eigen/Core>
#include <vector>

#include "analysis/lmi/blocks.h"
#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// One axis, ξ = [x1 x2 ẑ1 ẑ2 ẑ3 ũ] (6 states, ũ last): minimize ρ over the upper triangle
/// of P5 (the 5 × 5 block without ũ; P_y(ũ, ũ) = 1) and ρ, subject to, for every vertex,
/// −(P A_v + A_vᵀ P) + 2ρ(τ/ω0)E ≻ 0, P5 ≻ 0 (both with the margin ε relative to the
/// diagonal) and ρ > ρ_min, in y = C x̂ (C = diag(c)): A_y = C Â C⁻¹, P_y = C⁻¹P̂C⁻¹.
class RobustEdgeLmi {
 public:
  static constexpr int kStates = 6, kLag = 5, kEntries = 15;
  RobustEdgeLmi(const std::vector<Eigen::MatrixXd>& Ahat, double tau, double omega0, double rho_min,
                double eps);
  [[nodiscard]] const SymmetricEntries& vars() const { return vars_; }
  [[nodiscard]] SdpProblem Build(const Eigen::VectorXd& c) const;
  /// y of P5 (in the coordinates of the problem) and ρ.
  [[nodiscard]] Eigen::VectorXd ToY(const Eigen::MatrixXd& P5, double rho) const;

 private:
  const std::vector<Eigen::MatrixXd>* Ahat_;
  double tau_, omega0_, rho_min_, eps_;
  SymmetricEntries vars_;
};

}  // namespace adrcert::internal
