#pragma once
/// @file interval_search.h
/// The set {x ∈ [lo, hi] : pred(x)} as a union of intervals: a log-spaced scan, then
/// bisection of every change of the predicate to a relative tolerance (docs/theory.md §3).

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/common/outcome.h"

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
  /// Set by VerifyIntervals: every finite end is bracketed by a point verified true inside
  /// (the reported end) and a point verified false outside; range ends (and a lo = 0
  /// limit) are verified true at the range end.
  bool verified = false;
  /// The widest of those brackets, relative ((b − a)/b): the tolerance, or wider where the
  /// verified predicate stops deciding closer to the boundary.
  double bracket = 0.0;
  /// The verified-false points outside each finite end (set with `verified`).
  std::optional<double> lo_outside, hi_outside;
  /// The argument that proves every point between the ends (docs/theory.md §13), one of the
  /// kInterior… names; empty when only the ends are proved and the points between come from
  /// a scan (a narrow band between scan points could be missed): the interior is undecided.
  std::string_view interior;
  /// With `interior` set: the proof covers [max(lo, interior_from), hi] (an interval extended
  /// to lo = 0 by the ωT → 0 limit is proved from the range start).
  double interior_from = 0.0;
};

/// The crossing (guardian) argument: the verdict changes only at the real generalized
/// eigenvalues of the family's determinant and bialternate-sum pencils, and each piece
/// between them is decided at one point.
inline constexpr std::string_view kInteriorByCrossings = "crossings";
/// One verified certificate whose ω-scaling covers every smaller ω (a nested set).
inline constexpr std::string_view kInteriorByNestedCertificate = "nested_certificate";
/// The ωT scaling: the box's verdict at ω is the nominal verdict on (0, ω], itself proved.
inline constexpr std::string_view kInteriorByScaling = "omega_T_scaling";
/// A covering by cells, each proved at every point: a robust box's ω cell [x, y] by the
/// branch and bound of the box at y with its lags widened to [(x/y)·T_lo, T_hi] (the ωT
/// scaling).
inline constexpr std::string_view kInteriorByCovering = "covering";

/// A covering of a sampled loop's interval by cells whose one-step maps are proved free of
/// eigenvalues on the unit circle (the discrete guardian map on a Taylor model of A_d over
/// each cell), with one point proved Schur.
inline constexpr std::string_view kInteriorByGuardian = "guardian_covering";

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

/// Re-decides the intervals of `set` (found with a fast predicate) with a verified one:
/// an interval whose interior point (geometric mean of its ends) is verified false is
/// dropped as a phantom, one whose interior point is undecided is dropped and counted in
/// set.undecided. Each finite end e is then bracketed: its inside point is moved inward and
/// its outside point (e·(1 ± tol)) outward by growing factors until verified true and
/// verified false, and the bracket is bisected with the verified predicate to (b − a) ≤ tol·b
/// (an undecided midpoint stops it, and Interval::bracket says how wide it stayed). The
/// reported end is the verified-true side. Interval::verified says whether every end of that
/// interval was bracketed.
void VerifyIntervals(IntervalSet& set, const std::function<Verdict(double)>& verify,
                     double relative_tolerance);

/// The set {x : pred(x)} searched only inside the intervals of `within` (a superset, e.g.
/// the exact stable set for a certificate's set): FindIntervalsLog on each
/// [max(lo, scan.lo), hi or scan.hi]. A found interval that reaches the end of its superset
/// interval ends there (it cannot exceed it); one that starts at the start of a superset
/// interval beginning inside the range is not flagged lo_at_range_start (it starts at that
/// boundary); `adjust(superset, found)`, when given, then edits each found interval.
/// Undecided predicate values count as false and are added to the result's `undecided`.
/// @throws std::invalid_argument when the options are invalid.
IntervalSet FindIntervalsWithin(const IntervalSet& within, const LogScanOptions& scan,
                                const std::function<Verdict(double)>& pred,
                                const std::function<void(const Interval&, Interval&)>& adjust = {});

/// Largest x in [lo, hi] with pred(x) true given pred(lo) true and pred(hi) false,
/// by bisection in log space to relative tolerance tol.
double BisectLog(const std::function<bool(double)>& pred, double lo, double hi, double tol);

/// The end of a set known to be an interval (0, e] from a point lo inside it: steps up by
/// factors 1 + first_step·10^k (capped at cap) while pred holds, then bisects the last
/// bracket in log space to tol when it is wider than the first step. Returns the last point
/// where pred held (lo when the first step already fails).
double ExtendUpLog(const std::function<bool(double)>& pred, double lo, double cap,
                   double first_step, double tol);

}  // namespace adrcert
