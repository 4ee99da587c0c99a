#pragma once
/// @file robust_exact.h
/// The exact robust set for time-invariant parameters (docs/theory.md §11): the gains for which
/// every fixed point of the box — plant gain s, lag T (down to T → 0 when T_lo = 0, the
/// loop with u ≡ v) and frozen friction and compensation slopes — gives a Hurwitz loop.
///
/// Stability changes only where an eigenvalue crosses the imaginary axis (det A(θ) = 0 or
/// det(A(θ) ⊕ A(θ)) = 0), so the box is robustly stable iff the spectral abscissa
/// α(θ) = max Re λ(A(θ)) stays negative on it, and the robust edge in ω is where
/// max_θ α(θ) crosses 0 — at a corner of the box, or at a stationary point of α on an edge,
/// face or in the interior. The worst point is found by evaluating every corner, then
/// maximizing α from the worst corners and the centre by coordinate ascent (a 5-point grid
/// and golden section along each coordinate, repeated until no coordinate improves). At
/// the worst point the loop is checked by VerifyHurwitz (a proof for that point). The
/// corners are exact; the edge/face/interior maximization is a local search (cross-checked
/// against dense sampling in tests/robust_test.cc): the fast way to find a counterexample.
/// `stable` is a proof: where the search finds nothing unstable, the box is covered by
/// branch and bound with certified neighbourhoods (docs/theory.md §13; the loop is multi-affine in
/// the parameters, so one enclosed matrix per sub-box and one VerifyHurwitz prove the whole
/// sub-box), and `stable` holds only when every sub-box is proved; else the verdict is
/// undecided with the uncovered share.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

struct RobustExactOptions {
  int sweeps = 3;         ///< coordinate-ascent sweeps per start (0: corners only).
  int golden_steps = 14;  ///< golden-section steps per coordinate line.
  int max_cells = 1024;   ///< sub-boxes the covering proof may verify.
  /// The ω sets (RobustExactOmegaIntervals…): prove each interval at every point by the
  /// covering in ω (interior kInteriorByCovering, ends backed off to proved points and
  /// bracketed by proved-unstable ones; ~0.5–2 s a set at n = 1). false: the search's set
  /// alone, its ends and interior unproved (for comparisons of the search itself).
  bool prove_sets = true;
  /// Polled before each covering of the ω sets' proof (may be empty): once it returns true
  /// the proof stops there, and the intervals not yet proved keep the search's ends,
  /// unproved (the workflow's budget, StageRunner). AnalyzeRobustExact polls it before each
  /// sub-box of its covering: the sub-boxes left count as uncovered, and the box is not
  /// proved stable.
  std::function<bool()> stop;
  /// Empty when valid, else a message naming the field.
  [[nodiscard]] std::string Validate() const;
};

struct RobustExactResult {
  /// Proved: every point of the box is Hurwitz (the covering of every sub-box; the search
  /// found nothing unstable and its worst point is proved Hurwitz, worst_verdict).
  bool stable = false;
  /// The argument behind `stable`: "branch_and_bound", "omega_T_scaling" (set by the
  /// workflow from the nominal set, RobustExactFromNominal), empty when not stable.
  std::string_view proof;
  int cells = 0;                 ///< sub-boxes the covering verified.
  double uncovered_share = 1.0;  ///< share of the box (unit cube) the covering left unproved.
  std::string proof_note;        ///< why the covering stopped short, when it did.
  double spectral_abscissa = 0.0;  ///< α at the worst point found (estimate).
  RobustPoint worst;               ///< the worst point (tau = ∞ on an axis: the T → 0 limit).
  std::string worst_location;      ///< "corner", "edge", "face", "interior" or "nominal".
  HurwitzVerdict::Decision worst_verdict = HurwitzVerdict::Decision::kUndecided;
  int parameters = 0;   ///< dimension of the box (coordinates with lo < hi).
  int evaluations = 0;  ///< eigenvalue computations.
  /// Empty, or why the box was not searched (2^p corners of a 6n-state loop beyond ~2e9
  /// operations: then stable = false, worst_verdict undecided and the reports say so).
  std::string note;
};

/// The worst point of the box at the given gains. Splits into axes when box.decoupled().
/// @throws std::invalid_argument on an invalid box, gains or options.
RobustExactResult AnalyzeRobustExact(const RobustBox& box, const PhysicalGains& gains,
                                     const RobustExactOptions& options = {});

/// The ω (for fixed K̄, κ; gains.omega ignored) where the whole box is stable, decided by
/// max_θ α(ω, θ) < 0 (corners and the local search). Where RobustBox::nested_in_omega holds
/// the set is one interval from 0: the search at scan.lo and scan.hi, then bisection in log ω
/// to scan.relative_tolerance (~40 searches); else RobustExactOmegaIntervalsByScan. The
/// search's ends are then proved where only ωT matters (no friction or compensation slope)
/// and options.prove_sets: each interval is covered by ω cells, the cell [x, y] proved by the
/// branch and bound of the box at y with its lags widened to [(x/y)·T_lo, T_hi] (the ωT
/// scaling); a proved interval has Interval::interior = kInteriorByCovering, its ends backed
/// off the edge (1e-3, 1e-2 or 1e-1 of the end) to proved points, and `verified` with the
/// bracket up to a point proved unstable. An interval not proved keeps the search's ends,
/// with `verified` false and the interior undecided.
IntervalSet RobustExactOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                      const LogScanOptions& scan,
                                      const RobustExactOptions& options = {});

/// The same by a log scan of the quick search (corners and one sweep from the worst) at every
/// point and bisection of every sign change, each end then moved inward until the full search
/// holds there: any box (the test oracle of the bisection).
IntervalSet RobustExactOmegaIntervalsByScan(const RobustBox& box, const ScaledGains& gains,
                                            const LogScanOptions& scan,
                                            const RobustExactOptions& options = {});

/// The same set read off the nominal exact set where the ωT scaling decides it: the box is
/// the nominal plant with the lag T' ∈ [0, T] on every axis and nothing else uncertain
/// (s = 1, B_ref = B, B_model = B0, T_hi = T, no slope, same w_c), with n = 1 or decoupled
/// axes. The loop matrix is then ω·S⁻¹(Â − (ωT')⁻¹E)S (docs/theory.md §4, robust_certified_edge.cc),
/// so its stability depends on ω and T' only through ωT': the box is stable at ω iff the
/// nominal loop is stable at every ω' = ωT'/T ≤ ω, i.e. ω lies in the nominal set's first
/// interval when that interval starts at 0 (the reduced loop proved Hurwitz, the ωT → 0
/// limit; per axis for decoupled axes, whose nominal set is the intersection). The interval
/// is reported from scan.lo, as the scan would, with the nominal end and its verification
/// (a proof here, not a search). std::nullopt where the conditions fail (or the nominal set
/// does not start at 0): use RobustExactOmegaIntervals.
std::optional<IntervalSet> RobustExactFromNominal(const RobustBox& box, const Plant& plant,
                                                  DisturbanceCompensation w_c,
                                                  const IntervalSet& nominal,
                                                  const LogScanOptions& scan);
/// The same, where coupled axes that are modal (ModalBox at these gains) count as decoupled:
/// their loop is, exactly, the decoupled loop in x̃ = B0⁻¹x (robust_loop.h). gains may be null.
std::optional<IntervalSet> RobustExactFromNominal(const RobustBox& box, const Plant& plant,
                                                  DisturbanceCompensation w_c,
                                                  const IntervalSet& nominal,
                                                  const LogScanOptions& scan,
                                                  const ScaledGains* gains);

}  // namespace adrcert
