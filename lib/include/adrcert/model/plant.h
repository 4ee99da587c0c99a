#pragma once
/// @file plant.h
/// The cascade plant of docs/theory.md §1: x1' = x2, x2' = B u + h + q, u' = T⁻¹(v − u).

#include <Eigen/Core>

namespace adrcert {

/// Largest accepted 2-norm condition number of B and B0. The control law and every
/// certificate carry B⁻¹, and the certificates' blocks scale with it: at cond(B) = 1e10 a
/// certificate found at one ω no longer verifies in the ω scan (certify and bandwidth then
/// disagree), while up to 1e8 the answers agree with the well-conditioned plant's.
inline constexpr double kMaxInputMatrixCondition = 1e8;

/// Relative tolerance of Plant::model_matches: 8 units in the last place (8ε).
inline constexpr double kModelMatchTolerance = 8.0 * 2.220446049250313e-16;

/// The linear part of the plant (eq:general:nominal system), (eq:general:input dynamics).
struct Plant {
  Eigen::MatrixXd B;        ///< n×n true input matrix, non-singular, may be coupled.
  Eigen::MatrixXd B_model;  ///< n×n model gain B0 used by controller and observer (docs/theory.md §1).
  Eigen::VectorXd T;        ///< diagonal of the input time-constant matrix T, all > 0 [s].

  /// Number of axes n.
  [[nodiscard]] int n() const { return static_cast<int>(B.rows()); }
  /// True when B0 equals B up to representation: ‖B0 − B‖_F ≤ kModelMatchTolerance·‖B‖_F
  /// (the paper's case; §4–§7 assume it). A file's B_model that differs from B only in the
  /// last bits of its decimal digits counts as equal.
  [[nodiscard]] bool model_matches() const {
    return B_model.rows() == B.rows() && B_model.cols() == B.cols() &&
           (B_model - B).norm() <= kModelMatchTolerance * B.norm();
  }
};

/// A plant with B0 = B.
Plant MakePlant(const Eigen::MatrixXd& B, const Eigen::VectorXd& T);

/// Checks sizes (B, B0 square n×n, T of length n), the valid ranges (model/valid_ranges.h:
/// T in kTimeConstant, entries of B and B0 in kInputMatrixEntry with ‖·‖₂ ≥
/// kMinInputMatrixNorm) and that B and B0 are non-singular with condition number ≤
/// kMaxInputMatrixCondition.
/// @throws std::invalid_argument naming the field ("plant.B", "plant.B_model", "plant.T"),
///         the offending value and what was expected.
void ValidatePlant(const Plant& plant);

/// 2-norm condition number σ_max/σ_min (infinity when singular).
double ConditionNumber(const Eigen::MatrixXd& M);

}  // namespace adrcert
