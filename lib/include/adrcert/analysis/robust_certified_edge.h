#pragma once
/// @file robust_certified_edge.h
/// The robust certified ω set from one SDP per axis (docs/theory.md §11): where only ωT
/// matters and the lag enters through a positive semidefinite term.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "adrcert/analysis/edge.h"
#include "adrcert/analysis/robust_loop.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert {

/// Whether the certified robust set is one interval (0, ω_c] from one SDP per axis
/// (RobustCertifiedEdge): every T_lo = 0, no friction or compensation slope, n = 1 or
/// decoupled axes; else `why` says what fails.
/// @throws std::invalid_argument on an invalid box.
bool RobustOneSdpApplies(const RobustBox& box, std::string* why = nullptr);
/// The same with the gains known: also coupled axes that are alike — one T_hi, one s range
/// for all (s common or fixed), B_model = B_ref (to kModelMatchTolerance), one K̄ — whose edge
/// is the one-axis edge (RobustEdge::alike_axes; robust_certified_edge.cc).
/// @throws std::invalid_argument on an invalid box or a size mismatch.
bool RobustOneSdpApplies(const RobustBox& box, const ScaledGains& gains,
                         std::string* why = nullptr);

/// The upper end of the ω set with a common ũ-decoupled V (fixed κ, K̄; the box of
/// RobustOneSdpApplies with the gains). Only ωT matters and the lag enters through a positive
/// semidefinite term, so the set is (0, ω_c) with ω_c = 1/λ* of one linear SDP in (P5, λ = 1/ω) per
/// axis (the argument is written out in analysis/robust_certified_edge.cc).
/// Status kNotApplicable: the box is not one of RobustOneSdpApplies. `converged`: every
/// axis' barrier reached its duality-gap target.
struct RobustEdge : Edge {
  Eigen::MatrixXd P;    ///< the certificate in ξ at `omega` (kFound).
  double margin = 0.0;  ///< smallest Jacobi-scaled λ_min of P and the vertex blocks.
  /// No certificate of this form above it: ω_c ≤ omega_upper, from a witness frequency of the
  /// KYP condition on an axis with one vertex (robust_certified_edge.cc); +∞ where only the
  /// SDP answered.
  double omega_upper = std::numeric_limits<double>::infinity();
  int frequency_axes = 0;  ///< axes where the KYP condition gave λ*, a start and a stop.
  /// Coupled alike axes solved as one (B_ref = B_model = 1), the certificate lifted as
  /// Tᵀ(P ⊗ (B0B0ᵀ)⁻¹)T, T = blkdiag(I, B0), and verified on the n-axis box.
  bool alike_axes = false;
};
/// How RobustCertifiedEdge solves each axis: kAuto, on an axis with one vertex (no s range),
/// takes λ* from the KYP frequency condition (the SDP then starts from its Riccati solution
/// and stops within 3e-7 of it; omega_upper is set); kSdp always the plain SDP (the test
/// oracle).
enum class RobustEdgeMethod { kAuto, kSdp };

/// ω_c for the box and gains (gains.omega ignored), searched up to omega_hi; omega_ref (> 0,
/// e.g. the robust exact set's upper end) sets the SDP's scaling only; `margin` is
/// CheckPositiveDefinite's δ in the verification.
/// @throws std::invalid_argument on an invalid box, size mismatch or omega_hi ≤ 0.
RobustEdge RobustCertifiedEdge(const RobustBox& box, const ScaledGains& gains, double omega_hi,
                               double omega_ref = 0.0,
                               double margin = kDefaultPositiveDefiniteMargin,
                               RobustEdgeMethod method = RobustEdgeMethod::kAuto);

/// The edge's certificate carried to another ω of the same gains (the same P̂ in the ω-free
/// coordinates of robust_certified_edge.cc): a common V there when omega ≤ e.omega.
/// @throws std::invalid_argument when e has no certificate or omega ≤ 0.
Eigen::MatrixXd RobustEdgeCertificateAt(const RobustEdge& e, double omega);

}  // namespace adrcert
