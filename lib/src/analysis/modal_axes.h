#pragma once
// Internal: the modal split of coupled axes (docs/theory.md §7 and §11, "modal axes"). With
// B_model = B exactly and the same gains on every axis, the loop is, in x̃ = B0⁻¹x, ẑ̃ = B0⁻¹ẑ
// (the error coordinates likewise; ũ unchanged), n independent one-axis loops with B = 1:
// A = S⁻¹ÃS, S = blkdiag(B0⁻¹ on the x- and ẑ-type blocks, I on ũ). Shared by the robust box
// (robust_loop.cc, ModalBox), the nominal exact set (exact_stability.cc) and the block-diagonal
// certificate (certificate_search.cc). Not installed.

#include <Eigen/Core>
#include <Eigen/LU>

#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "axis_gains.h"

namespace adrcert::internal {

/// Every axis has axis 0's K̄ (exactly).
inline bool AllAxesAlike(const ScaledGains& g) {
  for (int i = 1; i < g.n(); ++i)
    if (!SameAxisGains(g, i, 0)) return false;
  return true;
}

/// The plant's law cancels B exactly and the gains are alike: the nominal loop splits.
inline bool ModalPlant(const Plant& plant, const ScaledGains& g) {
  return plant.n() > 1 && g.n() == plant.n() && plant.B_model == plant.B && AllAxesAlike(g);
}

/// SᵀP̃S, symmetrized, for P̃ in modal coordinates of `blocks` n-blocks whose first
/// `transformed` are x- or ẑ-type (S = B0⁻¹ there, I on the rest). Double precision: the
/// caller verifies the result.
inline Eigen::MatrixXd FromModal(const Eigen::MatrixXd& B0, const Eigen::MatrixXd& P_modal,
                                 int transformed) {
  const Eigen::Index n = B0.rows();
  const Eigen::MatrixXd X = B0.fullPivLu().solve(Eigen::MatrixXd::Identity(n, n));  // B0⁻¹
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(P_modal.rows(), P_modal.cols());
  for (int c = 0; c < transformed; ++c) S.block(c * n, c * n, n, n) = X;
  const Eigen::MatrixXd P = S.transpose() * P_modal * S;
  return 0.5 * (P + P.transpose());
}

}  // namespace adrcert::internal
