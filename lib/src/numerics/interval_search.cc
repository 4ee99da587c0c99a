#include "adrcert/numerics/interval_search.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/check.h"

namespace adrcert {

std::string LogScanOptions::Validate() const {
  using internal::Num;
  if (!(lo >= 1e-30) || !(lo <= 1e30))
    return "lo = " + Num(lo) + ": expected a number in [1e-30, 1e30]";
  if (!(hi > lo) || !(hi <= 1e30))
    return "hi = " + Num(hi) + ": expected a number > lo (" + Num(lo) + ") and <= 1e30";
  if (std::string e = internal::IntegerRangeError("points_per_decade", points_per_decade, 1, 10000);
      !e.empty())
    return e;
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

double ExtendUpLog(const std::function<bool(double)>& pred, double lo, double cap,
                   double first_step, double tol) {
  double step = first_step, hi = 0.0;
  while (lo < cap) {
    const double x = std::min(lo * (1.0 + step), cap);
    if (!pred(x)) {
      hi = x;
      break;
    }
    lo = x;
    step *= 10.0;
  }
  if (hi > 0.0 && hi > lo * (1.0 + first_step)) lo = BisectLog(pred, lo, hi, tol);
  return lo;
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

namespace {
// Brackets the end `e` of an interval whose inside lies towards `inside` (a verified-true
// interior point): returns the verified-true end point, and whether a verified-false point
// lies within tol of it outside. `outward` is +1 for an upper end, −1 for a lower end.
struct EndBracket {
  double end;
  bool bracketed;        // a verified-false point outside was found
  double width = 0.0;    // relative width of the final bracket
  double outside = 0.0;  // that verified-false point
};
EndBracket BracketEnd(const std::function<Verdict(double)>& verify, double e, double inside,
                      int outward, double tol, double limit, int& evals) {
  const double step = 1.0 + tol;
  double a = e;  // inside candidate
  double grow = step;
  Verdict va = verify(a);
  ++evals;
  while (va != Verdict::kProved) {  // move inward, never past the interior point
    a = outward > 0 ? std::max(a / grow, inside) : std::min(a * grow, inside);
    grow *= grow;
    va = verify(a);
    ++evals;
    if (a == inside) break;
  }
  if (va != Verdict::kProved) return {e, false};
  double b = outward > 0 ? e * step : e / step;  // outside candidate
  grow = step;
  Verdict vb = verify(b);
  ++evals;
  for (int k = 0; vb != Verdict::kRefuted && k < 30; ++k) {
    grow *= grow;
    const double nb = outward > 0 ? std::min(e * grow, limit) : std::max(e / grow, limit);
    if (nb == b) break;
    b = nb;
    vb = verify(b);
    ++evals;
  }
  if (vb != Verdict::kRefuted) return {a, false};
  // Bisection in log space between a (true) and b (false) with the verified predicate,
  // until the tolerance or an undecided midpoint (the proofs' resolution) stops it.
  while (std::abs(b - a) > tol * std::max(a, b)) {
    const double m = std::sqrt(a * b);
    const Verdict vm = verify(m);
    ++evals;
    if (vm == Verdict::kProved)
      a = m;
    else if (vm == Verdict::kRefuted)
      b = m;
    else
      break;
  }
  return {a, true, std::abs(b - a) / std::max(a, b), b};
}
}  // namespace

void VerifyIntervals(IntervalSet& set, const std::function<Verdict(double)>& verify, double tol) {
  std::vector<Interval> kept;
  for (std::size_t k = 0; k < set.intervals.size(); ++k) {
    Interval iv = set.intervals[k];
    const double lo_eff = std::max(iv.lo, set.range_lo);
    const double hi_eff = iv.hi ? *iv.hi : set.range_hi;
    const double mid = std::sqrt(lo_eff * hi_eff);
    const Verdict vm = verify(mid);
    ++set.evaluations;
    if (vm == Verdict::kRefuted) continue;  // a phantom of the fast predicate
    if (vm == Verdict::kUndecided) {
      ++set.undecided;
      continue;
    }
    bool ok = true;
    // Neighbouring intervals bound how far an outside point may move.
    const double below = k > 0 && set.intervals[k - 1].hi ? *set.intervals[k - 1].hi : set.range_lo;
    const double above = k + 1 < set.intervals.size() ? set.intervals[k + 1].lo : set.range_hi;
    // Brackets one end (outward +1: upper, −1: lower); a range end is verified at itself.
    auto end = [&](double e, int outward, double limit, std::optional<double>& outside) {
      const EndBracket r = BracketEnd(verify, e, mid, outward, tol, limit, set.evaluations);
      ok = ok && r.bracketed;
      iv.bracket = std::max(iv.bracket, r.width);
      if (r.bracketed) outside = r.outside;
      return r.end;
    };
    auto range_end = [&](double x) {
      ok = ok && verify(x) == Verdict::kProved;
      ++set.evaluations;
    };
    if (iv.hi)
      iv.hi = end(*iv.hi, +1, std::max(above, *iv.hi * (1.0 + tol)), iv.hi_outside);
    else
      range_end(set.range_hi);
    if (iv.lo > 0.0 && !iv.lo_at_range_start)
      iv.lo = end(iv.lo, -1, std::min(below, iv.lo / (1.0 + tol)), iv.lo_outside);
    else
      range_end(set.range_lo);
    iv.verified = ok;
    kept.push_back(iv);
  }
  set.intervals = std::move(kept);
}

IntervalSet FindIntervalsWithin(const IntervalSet& within, const LogScanOptions& scan,
                                const std::function<Verdict(double)>& pred,
                                const std::function<void(const Interval&, Interval&)>& adjust) {
  if (const std::string err = scan.Validate(); !err.empty()) throw std::invalid_argument(err);
  IntervalSet out;
  out.range_lo = scan.lo;
  out.range_hi = scan.hi;
  for (const Interval& ev : within.intervals) {
    LogScanOptions sub = scan;
    sub.lo = std::max(ev.lo, scan.lo);
    sub.hi = ev.hi ? *ev.hi : scan.hi;
    if (!(sub.hi > sub.lo)) continue;
    int undecided = 0;
    IntervalSet part = FindIntervalsLog(
        [&](double x) {
          const Verdict v = pred(x);
          undecided += v == Verdict::kUndecided;
          return v == Verdict::kProved;
        },
        sub);
    out.evaluations += part.evaluations;
    out.undecided += undecided;
    for (Interval iv : part.intervals) {
      if (iv.lo_at_range_start && ev.lo > scan.lo) iv.lo_at_range_start = false;
      if (!iv.hi && ev.hi) iv.hi = ev.hi;
      if (adjust) adjust(ev, iv);
      out.intervals.push_back(iv);
    }
  }
  return out;
}

}  // namespace adrcert
