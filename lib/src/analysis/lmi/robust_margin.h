#pragma once
// Internal: the SDP of the robust certificate (docs/theory.md §11, robust_certificate.cc): one
// quadratic V (or V = ξᵀ(P0 + τP1)ξ affine in τ = 1/T) for every vertex of the box, with the
// decay margin t at a fixed rate α. Not installed.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// The symmetric basis of the admissible P (N × N): full, or blkdiag(full N − n, diagonal n)
/// when the ũ block is decoupled; entries (i, j), i ≤ j, column after column.
struct RobustBasis {
  int N = 0;
  std::vector<std::pair<int, int>> entries;
  RobustBasis(int N_, bool u_decoupled, int n);
  [[nodiscard]] int size() const { return static_cast<int>(entries.size()); }
  /// The basis matrix of entry k: 1 at (i, j) and (j, i).
  [[nodiscard]] Eigen::MatrixXd E(int k) const;
  [[nodiscard]] Eigen::MatrixXd P(const Eigen::VectorXd& y) const;
  /// The entries of (P + Pᵀ)/2.
  [[nodiscard]] Eigen::VectorXd Y(const Eigen::MatrixXd& P) const;
};

/// The normalization I ⪯ P ⪯ cI of the margin problem: a certificate at α with cond(P) ≤ c
/// exists iff t* > 0.
inline constexpr double kRobustMaxCondition = 1e6;

/// At a fixed α, the blocks of "maximize t" (the objective c = e_t: a caller minimizes −cᵀy)
/// subject to −(A_iᵀP_i + P_iA_i) − 2αP_i ⪰ tI at every vertex i, P_i = P0 + τ_i·P1 (basis1 null:
/// P = P0); I ⪯ P(τ) ⪯ cI at every distinct τ_i; and −P1(ũ,ũ) ≥ 0 when P1 is used (lag_entry:
/// that entry's index in basis1: multi-convexity in τ). Variables y = (P0 entries, P1 entries,
/// t). Low-rank forms throughout (sdp/barrier.h).
SdpProblem RobustMarginProblem(const std::vector<Eigen::MatrixXd>& A,
                               const std::vector<double>& tau, const RobustBasis& basis,
                               const RobustBasis* basis1, int lag_entry, double alpha);

/// The discrete counterpart (the sampled loop's common V, sampled_robust_certificate.h): at a
/// fixed decay m ∈ [0, 1), "maximize t" subject to (1 − m)P − A_iᵀPA_i ⪰ tI at every sample
/// A_i and I ⪯ P ⪯ cI (c = kRobustMaxCondition). Variables y = (P's entries in `basis`, t).
/// Low-rank forms: with Z = [I, Aᵀ] the entry (i, j) of P gives
/// (1 − m)(e_ie_jᵀ + e_je_iᵀ) − (a_ia_jᵀ + a_ja_iᵀ), a_l = Aᵀe_l.
SdpProblem SteinMarginProblem(const std::vector<Eigen::MatrixXd>& A, const RobustBasis& basis,
                              double decay = 0.0);

}  // namespace adrcert::internal
