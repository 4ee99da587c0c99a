#pragma once
/// @file certified_edge.h
/// The upper end of the ω set with a block-diagonal certificate (fixed κ, K̄, B, T), from
/// one SDP: only ωT matters and the lag enters through a positive semidefinite term, so the
/// set is the interval (0, ω_c) and ω_c = 1/λ* for one linear SDP in (P̄c, P̄o, λ = 1/ω)
/// (docs/theory.md §7; the argument is written out in analysis/certified_edge.cc).

#include <Eigen/Core>
#include <functional>

#include "adrcert/analysis/edge.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// The edge of the optimized certificate's set. Status kNotApplicable: B0 ≠ B, the
/// certificate theory does not apply. `converged`: the duality-gap target is 1e-8 relative
/// on 1/ω.
struct CertifiedEdge : Edge {
  Eigen::MatrixXd Pc, Po;  ///< the certificate at `omega` (γ = 1).
  /// How the SDP was posed (the symmetry reduction written out in analysis/certified_edge.cc).
  /// Either way the reported n-axis certificate passed VerifyCertificate on the given plant.
  enum class Reduction {
    kNone,           ///< one SDP over all n axes.
    kIdenticalAxes,  ///< every axis has the same T and K̄ (B any): the one-axis SDP with B = 1,
                     ///< its certificate lifted as P̄ ⊗ (BBᵀ)⁻¹.
    kDecoupledAxes,  ///< B diagonal: one SDP per axis, the edge the smallest axis edge.
    kModalAxes,      ///< beyond 8 axes whose law cancels B with alike K̄ (any T_i): one SDP
                     ///< per distinct lag with B = 1, lifted from the modal coordinates.
  };
  Reduction reduction = Reduction::kNone;
};

/// ω_c for the plant and gains (gains.omega ignored), searched up to omega_hi; omega_ref
/// (> 0, e.g. the exact set's upper end) sets the SDP's scaling only. With reduce_axes, n > 1
/// axes that share T and K̄, or that B decouples, are solved as one-axis SDPs (the same edge,
/// proved in certified_edge.cc; `reduction` says which); where the lifted certificate fails
/// the verification the full SDP runs instead. Beyond 8 axes, coupled axes whose law cancels B
/// (B_model = B) with alike K̄ are solved per distinct lag in modal coordinates (kModalAxes;
/// up to 8 the full SDP answers, as it always has). reduce_axes = false always solves the full
/// SDP (the reduction's test oracle). `cancel` (may be empty) is polled before each Newton
/// step: once it returns true the search ends kUndecided with `cancelled` set.
/// @throws std::invalid_argument on size mismatch or omega_hi ≤ 0.
CertifiedEdge OptimizedCertifiedEdge(const Plant& plant, const ScaledGains& gains, double omega_hi,
                                     double omega_ref = 0.0, bool reduce_axes = true,
                                     const std::function<bool()>& cancel = {});

}  // namespace adrcert
