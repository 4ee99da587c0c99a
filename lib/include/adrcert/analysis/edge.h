#pragma once
/// @file edge.h
/// The upper end of a certified ω set found by one SDP (docs/theory.md §7 and §11): the
/// result shared by the optimized certificate's edge (certified_edge.h) and the robust
/// certificate's (robust_certified_edge.h).

#include <string_view>

namespace adrcert {

/// How an edge search ended.
enum class EdgeStatus {
  kFound,          ///< `omega` carries a verified certificate: so does every ω ≤ omega (the
                   ///< same P in the ω-free coordinates).
  kEmpty,          ///< the SDP is infeasible for every ω ≤ omega_hi (solver accuracy).
  kUndecided,      ///< the solver stopped without a point that passed the verification.
  kNotApplicable,  ///< the loop or box is outside the one-SDP argument (see the search).
};
/// "found", "empty", "undecided", "not_applicable".
std::string_view ToString(EdgeStatus s);

/// The end ω_c of a set (0, ω_c] certified by one verified certificate.
struct Edge {
  using Status = EdgeStatus;
  Status status = Status::kNotApplicable;
  double omega = 0.0;              ///< the verified end (kFound).
  bool reaches_range_end = false;  ///< the SDP's optimum is at omega_hi (the set may go on).
  /// The barrier reached its duality-gap target at a near-central point (its Newton
  /// decrement from a factorization consistent with a positive semidefinite Hessian); when
  /// false the end is still a verified certificate, but not shown to lie at the edge.
  bool converged = false;
  int newton_steps = 0;  ///< summed over the SDPs solved (one, or one per axis).
  /// The caller's cancel (its time budget) ended a solve: kUndecided, nothing proved.
  bool cancelled = false;
};

}  // namespace adrcert
