#pragma once
/// @file derivative_bounds.h
/// The derivative bounds of docs/theory.md §8 (the paper's Assumptions 2–3).

#include <utility>

#include "adrcert/common/fields.h"
#include "adrcert/model/valid_ranges.h"

namespace adrcert {

/// Bounds on the Lipschitz constants and time derivatives of h_u, h and q; all ≥ 0,
/// default 0. h1a, h1b: ∂h1/∂ẑ1, ∂h1/∂ẑ2; h2a, h2b: ∂h2/∂xd, ∂h2/∂xd'; qz1, qz2, qu: ∂q/∂x1,
/// ∂q/∂x2, ∂q/∂u; qt: ∂q/∂t.
struct DerivativeBounds {
  double h1a = 0, h1b = 0, h2a = 0, h2b = 0;
  double qz1 = 0, qz2 = 0, qu = 0, qt = 0;

  /// The field list (model/fields.h): every bound in [0, 1e30] (ranges::kDerivativeBound).
  template <class Archive>
  void Serialize(Archive* a) {
    using D = DerivativeBounds;
    static constexpr std::pair<const char*, double D::*> kFields[] = {
        {"h1a", &D::h1a}, {"h1b", &D::h1b}, {"h2a", &D::h2a}, {"h2b", &D::h2b},
        {"qz1", &D::qz1}, {"qz2", &D::qz2}, {"qu", &D::qu},   {"qt", &D::qt}};
    for (const auto& [name, member] : kFields)
      a->Visit(name, &(this->*member), ranges::kDerivativeBound);
  }
};

}  // namespace adrcert
