#include "adrcert/analysis/exact_stability.h"

#include <array>
#include <cmath>

#include "adrcert/model/fields.h"
#include "adrcert/numerics/spectral.h"

namespace adrcert {

ExactStability AnalyzeExactStability(const Plant& plant, const PhysicalGains& gains,
                                     DisturbanceCompensation wc) {
  ExactStability out;
  out.poles = Eigenvalues(InterconnectionMatrix(plant, gains, wc));
  out.spectral_abscissa = out.poles.real().maxCoeff();
  out.stable = out.spectral_abscissa < 0.0;
  return out;
}

bool ReducedLoopIsHurwitz(const Plant& plant, const PhysicalGains& gains,
                          DisturbanceCompensation wc) {
  return SpectralAbscissa(ReducedInterconnectionMatrix(plant, gains, wc)) < 0.0;
}

IntervalSet StableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                 DisturbanceCompensation wc, const LogScanOptions& options) {
  ScaledGains g = gains;
  auto stable = [&](double omega) {
    g.omega = omega;
    return SpectralAbscissa(InterconnectionMatrix(plant, ToPhysical(g), wc)) < 0.0;
  };
  IntervalSet set = FindIntervalsLog(stable, options);
  if (!set.empty() && set.intervals.front().lo_at_range_start) {
    g.omega = 1.0;
    if (ReducedLoopIsHurwitz(plant, ToPhysical(g), wc)) {
      // Singular-perturbation limit ωT → 0 (MATH.md §3 time scaling): the set reaches 0.
      set.intervals.front().lo = 0.0;
      set.intervals.front().lo_at_range_start = false;
    }
  }
  return set;
}

TimeConstantLimit MaxStableTimeConstant(const Plant& plant, const PhysicalGains& gains,
                                        DisturbanceCompensation wc) {
  TimeConstantLimit out;
  if (!ReducedLoopIsHurwitz(plant, gains, wc)) return out;
  Plant p = plant;
  auto stable = [&](double s) {
    p.T = s * plant.T;
    return SpectralAbscissa(InterconnectionMatrix(p, gains, wc)) < 0.0;
  };
  LogScanOptions opt;
  opt.lo = 1e-8;
  opt.hi = 1e8;
  opt.points_per_decade = 20;
  opt.relative_tolerance = 1e-10;
  const IntervalSet set = FindIntervalsLog(stable, opt);
  if (set.empty() || !set.intervals.front().lo_at_range_start) return out;
  const Interval& first = set.intervals.front();
  if (first.hi) {
    out.status = TimeConstantLimit::Status::kFound;
    out.scale = *first.hi;
  } else {
    out.status = TimeConstantLimit::Status::kStableThroughout;
    out.scale = opt.hi;
  }
  out.T_max = out.scale * plant.T;
  return out;
}

std::string_view ToString(TimeConstantLimit::Status s) {
  // In declaration order: kFound, kStableThroughout, kUnstableAsTtoZero.
  return NameByIndex(s, {"found", "stable_throughout_range", "unstable_as_T_to_0"});
}

}  // namespace adrcert
