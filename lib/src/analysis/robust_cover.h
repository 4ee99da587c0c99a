#pragma once
// Internal: the proof that every fixed point of a RobustBox gives a Hurwitz loop, by branch
// and bound with certified neighbourhoods (docs/theory.md §13). Not installed.
//
// Every parameter — s, τ = T⁻¹, the friction slope, the compensation secant and slope —
// enters RobustLoopMatrix multi-affinely, so the loop at any point of a sub-box is a convex
// combination of the sub-box's vertex matrices (product weights). One P — the Lyapunov
// solution at the sub-box's centre, P ≻ 0 proved — with the decrease AᵀP + PA ≺ 0 proved at
// every vertex (VerifiedLyapunovDecrease, each vertex matrix boxed by the assembly's
// rounding, 16·N·u of its entries) proves the whole sub-box Hurwitz. The secant and the
// slope are separate coordinates here (the frozen box, secant = slope, is its diagonal),
// so a covering proves the frozen box; a sub-box proved unstable is not a counterexample
// of the frozen box and is left uncovered. A sub-box the centre's P does not prove is tried
// with a common V of the sub-box (SearchRobustCertificate, which verifies it): a V for
// time-varying parameters holds at every fixed point, and a lag range reaching T = 0 (a ray
// in τ, which the centre's P cannot cover) is covered by its ũ-decoupled V.

#include <functional>
#include <string>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/model/gains.h"

namespace adrcert::internal {

struct RobustCover {
  bool covered = false;         ///< every point of the box proved Hurwitz.
  /// The share of the box (unit-cube volume) not proved; with a lag range reaching 0 (split
  /// at kRaySplit·T_hi) the larger of the two parts' shares.
  double uncovered_share = 1.0;
  int cells = 0;                ///< sub-boxes verified.
  std::string note;             ///< why the covering stopped short, when it did.
};

/// Covers the box by bisection of its widest unit coordinate, at most max_cells
/// verifications, sub-boxes no narrower than 2⁻²⁴ of a coordinate. A lag range reaching 0
/// is covered in two parts: T ≤ T_hi/10 by the ũ-decoupled V, the rest by the centre's P.
/// `stop` (may be empty) is polled before each sub-box: once true, the sub-boxes left count
/// as uncovered ("stopped at the time limit").
///
/// With `decide_only` the covering ends as soon as it cannot succeed: a sub-box left
/// uncovered (proved unstable, or at the resolution limit), more sub-boxes queued than the
/// budget has verifications left, or the first part of a lag range reaching 0 uncovered (the
/// second is then not tried). `covered` is the same as without it; `uncovered_share` and
/// `cells` then count only what was tried.
RobustCover CoverRobustBox(const RobustBox& box, const PhysicalGains& gains, int max_cells,
                           const std::function<bool()>& stop = {}, bool decide_only = false);

}  // namespace adrcert::internal
