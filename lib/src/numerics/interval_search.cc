#include "adrcert/numerics/interval_search.h"

#include <cmath>
#include <stdexcept>

#include "check.h"

namespace adrcert {

std::string LogScanOptions::Validate() const {
  using internal::Num;
  if (!(lo >= 1e-30) || !(lo <= 1e30))
    return "lo = " + Num(lo) + ": expected a number in [1e-30, 1e30]";
  if (!(hi > lo) || !(hi <= 1e30))
    return "hi = " + Num(hi) + ": expected a number > lo (" + Num(lo) + ") and <= 1e30";
  if (points_per_decade < 1 || points_per_decade > 10000)
    return "points_per_decade = " + std::to_string(points_per_decade) +
           ": expected an integer in [1, 10000]";
  if (!(relative_tolerance >= 1e-15 && relative_tolerance < 0.1))
    return "relative_tolerance = " + Num(relative_tolerance) +
           ": expected a number in [1e-15, 0.1)";
  return {};
}

std::optional<double> IntervalSet::sup() const {
  if (intervals.empty()) return std::nullopt;
  return intervals.back().hi;
}

namespace {
// Bisects in log space between a (pred = va) and b (pred = !va) until (b − a) ≤ tol·b;
// returns the end of the final bracket where pred is true.
double Boundary(const std::function<bool(double)>& pred, double a, double b, bool va, double tol,
                int& evals) {
  while (b - a > tol * b) {
    const double m = std::sqrt(a * b);
    ++evals;
    if (pred(m) == va)
      a = m;
    else
      b = m;
  }
  return va ? a : b;
}
}  // namespace

double BisectLog(const std::function<bool(double)>& pred, double lo, double hi, double tol) {
  int evals = 0;
  return Boundary(pred, lo, hi, true, tol, evals);
}

IntervalSet FindIntervalsLog(const std::function<bool(double)>& pred, const LogScanOptions& opt) {
  if (const std::string err = opt.Validate(); !err.empty()) throw std::invalid_argument(err);
  IntervalSet out;
  out.range_lo = opt.lo;
  out.range_hi = opt.hi;
  const double decades = std::log10(opt.hi / opt.lo);
  const int steps = std::max(1, static_cast<int>(std::ceil(decades * opt.points_per_decade)));
  double x_prev = opt.lo;
  bool v_prev = pred(x_prev);
  ++out.evaluations;
  std::optional<double> open_lo;  // start of the interval being traversed
  if (v_prev) open_lo = opt.lo;
  for (int k = 1; k <= steps; ++k) {
    const double x = k == steps ? opt.hi : opt.lo * std::pow(10.0, decades * k / steps);
    const bool v = pred(x);
    ++out.evaluations;
    if (v != v_prev) {
      const double edge =
          Boundary(pred, x_prev, x, v_prev, opt.relative_tolerance, out.evaluations);
      if (v) {
        open_lo = edge;
      } else {
        Interval iv;
        iv.lo = open_lo.value_or(opt.lo);
        iv.hi = edge;
        iv.lo_at_range_start = iv.lo == opt.lo;
        out.intervals.push_back(iv);
        open_lo.reset();
      }
    }
    x_prev = x;
    v_prev = v;
  }
  if (open_lo) {
    Interval iv;
    iv.lo = *open_lo;
    iv.lo_at_range_start = *open_lo == opt.lo;
    out.intervals.push_back(iv);  // hi empty: still true at the top of the range
  }
  return out;
}

}  // namespace adrcert
