#pragma once
/// @file uncertainty.h
/// What the designer does not know exactly (docs/theory.md §11): the plant gain B = diag(s)·B0
/// for s in a box (B0 = B_model, what observer and law use) and the lag T in a range whose
/// lower end may be 0. The scenario's optional `uncertainty` field.

#include <Eigen/Core>
#include <optional>

#include "adrcert/model/plant.h"

namespace adrcert {

struct Uncertainty {
  /// s ∈ [B_scale_lo, B_scale_hi]: one entry (a common s, B = s·B0) or one per axis
  /// (independent s_i, B = diag(s)·B0). Empty (both): B is the plant's B, s ≡ 1 relative to it.
  Eigen::VectorXd B_scale_lo, B_scale_hi;
  /// T_i ∈ [T_lo_i, T_hi_i] per axis (a single pair is stored per axis). Empty (both): the
  /// plant's T, fixed.
  Eigen::VectorXd T_lo, T_hi;
  [[nodiscard]] bool has_B_scale() const { return B_scale_lo.size() > 0; }
  [[nodiscard]] bool has_T() const { return T_lo.size() > 0; }
};

/// Checks sizes (B_scale of length 1 or n, T of length n), ranges (s in
/// ranges::kBScale, T_hi in ranges::kTimeConstant, T_lo 0 or in it), lo ≤ hi, and that every
/// corner's B = diag(s)·B_model keeps the plant's limits (ValidatePlant).
/// @throws std::invalid_argument naming the field ("uncertainty.B_scale",
///         "uncertainty.T"), the value and what was expected.
void ValidateUncertainty(const Uncertainty& u, const Plant& plant);

}  // namespace adrcert
