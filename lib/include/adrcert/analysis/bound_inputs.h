#pragma once
/// @file bound_inputs.h
/// What the perturbation bounds of docs/theory.md §8 are computed from: the derivative bounds of
/// h_u, h, q and the reference's derivative bounds x_b1..x_b3.

#include <Eigen/Core>
#include <string>

#include "adrcert/model/derivative_bounds.h"

namespace adrcert {

/// The input bounds of docs/theory.md §8: derivative bounds and the trajectory's x_b1..x_b3.
struct BoundInputs {
  DerivativeBounds d;
  double xb1 = 0.0, xb2 = 0.0, xb3 = 0.0;
  /// Per-axis sup bounds for the tight (L1) bound: |xd'''_i| ≤ xd3[i] and, for exogenous
  /// disturbances, |z3'_i| ≤ z3rate[i].
  Eigen::VectorXd xd3, z3rate;
  /// True when z3' is exogenous (h ≡ 0 in the loop's dynamics and q = q(t)): the tight
  /// bound then applies without the small-gain step.
  bool exogenous = true;
  std::string source;  ///< "scenario" or "models" (how the derivative bounds were set).
};

}  // namespace adrcert
