#include "adrcert/analysis/exact_stability.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "adrcert/model/fields.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

namespace {
// The stable set of a one-parameter family of closed-loop matrices: a double-precision scan
// of the spectral abscissa, the lo = 0 limit when the first scan point is stable and the
// reduced loop is proved Hurwitz (singular perturbation ωT → 0, MATH.md §3), then every
// interval re-decided and its ends bracketed by VerifyHurwitz.
template <class MatrixAt>
IntervalSet VerifiedStableSet(const MatrixAt& matrix, const LogScanOptions& options,
                              bool reduced_loop_hurwitz) {
  IntervalSet set =
      FindIntervalsLog([&](double x) { return SpectralAbscissa(matrix(x)) < 0.0; }, options);
  if (!set.empty() && set.intervals.front().lo_at_range_start && reduced_loop_hurwitz) {
    set.intervals.front().lo = 0.0;
    set.intervals.front().lo_at_range_start = false;
  }
  VerifyIntervals(
      set, [&](double x) { return AsVerified(VerifyHurwitz(matrix(x))); },
      options.relative_tolerance);
  return set;
}
}  // namespace

ExactStability AnalyzeExactStability(const Plant& plant, const PhysicalGains& gains,
                                     DisturbanceCompensation wc) {
  ExactStability out;
  const Eigen::MatrixXd M = InterconnectionMatrix(plant, gains, wc);
  out.poles = Eigenvalues(M);
  out.spectral_abscissa = out.poles.real().maxCoeff();
  out.verdict = VerifyHurwitz(M).decision;
  return out;
}

bool ReducedLoopIsHurwitz(const Plant& plant, const PhysicalGains& gains,
                          DisturbanceCompensation wc) {
  return VerifyHurwitz(ReducedInterconnectionMatrix(plant, gains, wc)).stable();
}

IntervalSet StableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                 DisturbanceCompensation wc, const LogScanOptions& options) {
  ScaledGains g = gains;
  auto matrix = [&](double omega) {
    g.omega = omega;
    return InterconnectionMatrix(plant, ToPhysical(g), wc);
  };
  ScaledGains g1 = gains;
  g1.omega = 1.0;
  return VerifiedStableSet(matrix, options, ReducedLoopIsHurwitz(plant, ToPhysical(g1), wc));
}

TimeConstantLimit MaxStableTimeConstant(const Plant& plant, const ScaledGains& gains,
                                        DisturbanceCompensation wc) {
  TimeConstantLimit out;
  // M(1, s·ωT): the loop at unit bandwidth with the lag scaled by s·ω (MATH.md §3).
  ScaledGains g1 = gains;
  g1.omega = 1.0;
  const PhysicalGains p1 = ToPhysical(g1);
  const double w = gains.omega;
  Plant p = plant;
  auto matrix = [&](double s) {
    p.T = (s * w) * plant.T;
    return InterconnectionMatrix(p, p1, wc);
  };
  const double x_ref = w * plant.T.maxCoeff();  // ω·max T at s = 1
  LogScanOptions opt;
  opt.lo = std::min(1e-6 / x_ref, 0.5);  // s = 1 always inside the range
  opt.hi = std::max(1e8 / x_ref, 2.0);
  opt.points_per_decade = 20;
  opt.relative_tolerance = 1e-10;
  const IntervalSet set = VerifiedStableSet(matrix, opt, ReducedLoopIsHurwitz(plant, p1, wc));
  out.intervals = set;
  for (const Interval& iv : set.intervals) {
    if (!(iv.lo <= 1.0 && (!iv.hi || *iv.hi >= 1.0))) continue;
    if (!iv.hi) {
      out.status = TimeConstantLimit::Status::kStableThroughout;
      out.scale = opt.hi;
    } else if (iv.verified) {
      out.status = TimeConstantLimit::Status::kFound;
      out.scale = *iv.hi;
    } else {
      out.status = TimeConstantLimit::Status::kUndecided;
      out.scale = *iv.hi;
    }
    out.T_max = out.scale * plant.T;
  }
  return out;
}

std::string_view ToString(TimeConstantLimit::Status s) {
  // In declaration order: kFound, kStableThroughout, kScenarioUnstable, kUndecided.
  return NameByIndex(s, {"found", "stable_throughout_range", "scenario_T_unstable", "undecided"});
}

}  // namespace adrcert
