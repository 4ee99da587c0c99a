#pragma once
/// @file certified_bounds.h
/// The Lyapunov bounds of docs/theory.md §8 for a loop's certificates, side by side: the
/// margin-optimal certificate's and the bound-tuned one's, and the best of the two.

#include <Eigen/Core>
#include <optional>

#include "adrcert/analysis/bound_inputs.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/lyapunov_bounds.h"

namespace adrcert {

/// The Lyapunov bounds of the scenario's certificates: for the margin-optimal certificate
/// (docs/theory.md §7) and for the one tuned to minimize the sound e1 bound.
struct CertifiedBounds {
  BoundInputs inputs;
  OptimizedCertificate certificate;  ///< margin-optimal (status kNotApplicable: no theory).
  LyapunovBounds margin_bounds;      ///< §8 for `certificate` (valid = Λ_V > 0).
  BoundTunedCertificate tuned;       ///< §8 minimized over P.
  /// The best of the two, per quantity (each is a valid bound): empty where none.
  std::optional<double> ultimate_zeta, paper_ultimate_zeta;
  std::optional<Eigen::VectorXd> ultimate_e1;
};

}  // namespace adrcert
