#pragma once
/// @file exact_stability.h
/// Exact linear stability of the closed loop (docs/theory.md §3): spectral abscissa, the stable
/// observer-bandwidth set, and the largest input time constant that keeps given gains stable.

#include <Eigen/Core>
#include <string_view>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

struct ExactStability {
  /// Proved by VerifyHurwitz (numerics/verified.h, method kHurwitzMethod) for the closed-loop
  /// matrix as assembled in double precision; kUndecided when neither proof succeeds.
  HurwitzVerdict::Decision verdict = HurwitzVerdict::Decision::kUndecided;
  double spectral_abscissa = 0.0;  ///< α = max Re λ from the balanced double eigenvalues
                                   ///< (an estimate; the verdict does not rest on its sign).
  Eigen::VectorXcd poles;          ///< all 6n closed-loop eigenvalues (estimates).
  /// verdict == kStable (a proof, never a guess).
  [[nodiscard]] bool stable() const { return verdict == HurwitzVerdict::Decision::kStable; }
};

/// Closed-loop poles of InterconnectionMatrix(plant, gains, wc) and the verified verdict.
ExactStability AnalyzeExactStability(const Plant& plant, const PhysicalGains& gains,
                                     DisturbanceCompensation wc);

/// Whether ReducedInterconnectionMatrix (T → 0) is proved Hurwitz.
bool ReducedLoopIsHurwitz(const Plant& plant, const PhysicalGains& gains,
                          DisturbanceCompensation wc);

/// The ω with a stable closed loop for fixed scaled gains K̄, κ (gains.omega is ignored),
/// plant B, B0, T: log scan of α(ω) in double precision over options, bisection of every
/// sign change, then VerifyIntervals with VerifyHurwitz: phantom intervals are dropped and
/// every end is bracketed by a proved-stable point inside and a proved-unstable point
/// outside at options.relative_tolerance (Interval::verified). An interval whose first
/// scan point is stable starts at 0 (lo = 0) when the reduced loop is proved Hurwitz: by the
/// time scaling of docs/theory.md §3 small ω is the singular-perturbation limit ωT → 0. Otherwise
/// it starts at options.lo with lo_at_range_start set. An interval still stable at
/// options.hi has hi empty: stability for ω → ∞ is not proved (reports print the range end
/// with open_at_range_end).
/// @throws std::invalid_argument on invalid options or size mismatch.
/// One axis: the set comes from the crossings, not a scan. By the ωT scaling,
/// eig M(ω) = ω·eig(Â0 + ω⁻¹Â1) (checked numerically), so stability changes only where
/// Â0 + μÂ1 is singular or has two eigenvalues summing to zero (a guardian map: two
/// generalized eigenvalue problems, 6×6 and 15×15); each piece between those μ is decided at
/// one point, a coarse scan (4 points a decade) must agree, and the ends are verified as
/// above. This also finds intervals narrower than the scan step. Up to 4 axes (every loop
/// the commands take) the same (per-block scaling); beyond, the scan, whose interiors are
/// reported undecided
/// (Interval::interior). An interval extended to 0 by the ωT → 0 limit is proved from the
/// range start unless every piece below the range is decided stable too.
IntervalSet StableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                 DisturbanceCompensation wc, const LogScanOptions& options);

/// Closes the ωT → 0 tail of a crossing-proved set with a nested certificate: where the
/// first interval of `exact` starts at 0 with its interior proved from some ω_a > 0, and
/// `nested`'s first interval (0, ω_c] is proved by one certificate for every ω ≤ ω_c
/// (kInteriorByNestedCertificate; a certificate proves stability) with ω_c ≥ ω_a, the whole
/// first interval of `exact` is proved (interior_from = 0).
void CloseTailByCertificate(IntervalSet& exact, const IntervalSet& nested);

/// The scan for every n (the oracle of the crossings in the tests).
IntervalSet StableOmegaIntervalsByScan(const Plant& plant, const ScaledGains& gains,
                                       DisturbanceCompensation wc, const LogScanOptions& options);

/// The uniform scalings s of the plant's T (T' = s·T) that keep given gains stable.
struct TimeConstantLimit {
  enum class Status {
    kFound,             ///< the scenario's T (s = 1) is proved stable and the interval
                        ///< containing it ends at `scale` (proved unstable just above).
    kStableThroughout,  ///< s = 1 lies in an interval still stable at the top of the range.
    kScenarioUnstable,  ///< s = 1 is in no stable interval and the scenario's loop is proved
                        ///< unstable (T_max is null).
    kUndecided,         ///< s = 1 lies in a stable interval whose upper end could not be
                        ///< bracketed by proofs, or in no interval without being proved
                        ///< unstable (T_max is null then).
  };
  Status status = Status::kScenarioUnstable;
  double scale = 0.0;     ///< s_max (kFound), or the top of the range (kStableThroughout).
  Eigen::VectorXd T_max;  ///< s_max · T (diagonal), for kFound / kStableThroughout.
  /// Every stable interval of s (verified ends); lo = 0 when the reduced loop is proved
  /// Hurwitz and the scan's first point is stable (singular-perturbation limit ωT → 0).
  IntervalSet intervals;
};

/// "found", "stable_throughout_range", "scenario_T_unstable", "undecided".
std::string_view ToString(TimeConstantLimit::Status s);

/// Stability depends on T only through ωT (spec M(ω, T) = ω·spec M(1, ωT), docs/theory.md §3), so
/// the scan runs on M(1, s·ωT) with s·ω·max T from 1e-6 to 1e8 (20 points per decade,
/// bisection to 1e-10, verified ends): far from the round-off of a lag pole 1/T ≫ ω.
TimeConstantLimit MaxStableTimeConstant(const Plant& plant, const ScaledGains& gains,
                                        DisturbanceCompensation wc);

}  // namespace adrcert
