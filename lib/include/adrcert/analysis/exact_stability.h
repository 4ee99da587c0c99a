#pragma once
/// @file exact_stability.h
/// Exact linear stability of the closed loop (MATH.md §3): spectral abscissa, the stable
/// observer-bandwidth set, and the largest input time constant that keeps given gains stable.

#include <Eigen/Core>
#include <string_view>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/interval_search.h"

namespace adrcert {

struct ExactStability {
  bool stable = false;             ///< α < 0.
  double spectral_abscissa = 0.0;  ///< α = max Re λ of InterconnectionMatrix.
  Eigen::VectorXcd poles;          ///< all 6n closed-loop eigenvalues.
};

/// Closed-loop poles of InterconnectionMatrix(plant, gains, wc).
ExactStability AnalyzeExactStability(const Plant& plant, const PhysicalGains& gains,
                                     DisturbanceCompensation wc);

/// Whether ReducedInterconnectionMatrix (T → 0) is Hurwitz.
bool ReducedLoopIsHurwitz(const Plant& plant, const PhysicalGains& gains,
                          DisturbanceCompensation wc);

/// The ω with a stable closed loop for fixed scaled gains K̄, κ (gains.omega is ignored),
/// plant B, B0, T: log scan over options, bisection of every sign change of α(ω).
/// An interval whose first scan point is stable starts at 0 (lo = 0) when the reduced loop
/// is Hurwitz: by the time scaling of MATH.md §3 small ω is the singular-perturbation limit
/// ωT → 0. Otherwise it starts at options.lo with lo_at_range_start set.
/// @throws std::invalid_argument on invalid options or size mismatch.
IntervalSet StableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                 DisturbanceCompensation wc, const LogScanOptions& options);

/// The largest uniform scaling of the plant's T that keeps given gains stable.
struct TimeConstantLimit {
  enum class Status {
    kFound,             ///< stable for every s·T with 0 < s ≤ scale, unstable just above.
    kStableThroughout,  ///< stable over the whole searched range of s (no limit found).
    kUnstableAsTtoZero  ///< the reduced loop (T → 0) is not Hurwitz: no stable T near 0.
  };
  Status status = Status::kUnstableAsTtoZero;
  double scale = 0.0;     ///< s_max (kFound), or the top of the range (kStableThroughout).
  Eigen::VectorXd T_max;  ///< s_max · T (diagonal), valid for kFound / kStableThroughout.
};

/// "found", "stable_throughout_range", "unstable_as_T_to_0".
std::string_view ToString(TimeConstantLimit::Status s);

/// Searches s ∈ [1e-8, 1e8] (log scan, 20 points per decade, bisection to 1e-10).
TimeConstantLimit MaxStableTimeConstant(const Plant& plant, const PhysicalGains& gains,
                                        DisturbanceCompensation wc);

}  // namespace adrcert
