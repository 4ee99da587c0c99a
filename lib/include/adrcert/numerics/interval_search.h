#pragma once
/// @file interval_search.h
/// The set {x ∈ [lo, hi] : pred(x)} as a union of intervals: a log-spaced scan, then
/// bisection of every change of the predicate to a relative tolerance (MATH.md §3).

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace adrcert {

struct LogScanOptions {
  double lo = 1e-4;                   ///< lower end of the searched range, > 0.
  double hi = 1e6;                    ///< upper end, > lo.
  int points_per_decade = 40;         ///< scan density; a sub-interval narrower than one scan
                                      ///< step (a factor 10^(1/points_per_decade)) can be missed.
  double relative_tolerance = 1e-10;  ///< bisection stops when (b − a) ≤ tol · b.

  /// Empty when valid, else a message naming the field, its value and the constraint.
  [[nodiscard]] std::string Validate() const;
};

/// One interval of the set. `lo_at_range_start` / `hi_open` say the predicate still held
/// at the first / last scan point, so the true interval may extend beyond the range.
struct Interval {
  double lo = 0.0;
  std::optional<double> hi;  ///< empty: predicate held at the top of the range.
  bool lo_at_range_start = false;
};

struct IntervalSet {
  std::vector<Interval> intervals;
  double range_lo = 0.0, range_hi = 0.0;
  int evaluations = 0;  ///< predicate calls made.
  /// Certificate sets only: intervals dropped because the independent re-verification at
  /// an interior point disagreed (0 in a healthy run).
  int verification_failures = 0;
  /// Certificate sets only: scan or bisection points where the existence test was
  /// undecided (counted as not certified; 0 in a healthy run).
  int undecided = 0;
  [[nodiscard]] bool empty() const { return intervals.empty(); }
  /// Upper end of the highest interval (empty when none or open).
  [[nodiscard]] std::optional<double> sup() const;
};

/// Scans pred on the log grid lo·10^(k/points_per_decade) (hi always included) and
/// bisects each change of value in log space to the relative tolerance. The reported
/// boundaries are the points of the bracket where the predicate holds, so each reported
/// interval lies inside the true set up to the tolerance.
/// @throws std::invalid_argument when the options are invalid.
IntervalSet FindIntervalsLog(const std::function<bool(double)>& pred,
                             const LogScanOptions& options);

/// Largest x in [lo, hi] with pred(x) true given pred(lo) true and pred(hi) false,
/// by bisection in log space to relative tolerance tol.
double BisectLog(const std::function<bool(double)>& pred, double lo, double hi, double tol);

}  // namespace adrcert
