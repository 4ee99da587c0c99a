#include "adrcert/analysis/robust_exact.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "adrcert/numerics/spectral.h"
#include "common/check.h"
#include "robust_coordinates.h"
#include "robust_cover.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::RobustCoordinates;

constexpr double kInvPhi = 0.6180339887498949;
// Corner eigenvalue work (2^p · (6n)³) beyond which the box is not searched (~seconds).
constexpr double kMaxExactWork = 2e9;

// α at the unit point u, with the T → 0 limit (reduced loop) where a vanishing lag sits at 0.
struct Evaluator {
  const RobustBox& box;
  const PhysicalGains& gains;
  const RobustCoordinates& coords;
  int evaluations = 0;
  double operator()(const VectorXd& u) {
    ++evaluations;
    const RobustPoint th = coords.Frozen(u);
    double a = SpectralAbscissa(RobustLoopMatrix(box, gains, th));
    if (coords.AtVanishingLag(u)) {
      ++evaluations;
      a = std::max(a, SpectralAbscissa(RobustReducedLoopMatrix(box, gains, th)));
    }
    return a;
  }
};

// Maximizes f along coordinate k from u (5-point grid, then golden section on the bracket).
double LineMax(Evaluator& f, VectorXd& u, double fu, int k, int golden_steps) {
  double best_x = u[k], best = fu;
  VectorXd v = u;
  const double grid[5] = {0.0, 0.25, 0.5, 0.75, 1.0};
  double vals[5];
  int jbest = 0;
  for (int j = 0; j < 5; ++j) {
    v[k] = grid[j];
    vals[j] = (grid[j] == u[k]) ? fu : f(v);
    if (j == 0 || vals[j] > vals[jbest]) jbest = j;
  }
  if (vals[jbest] > best) {
    best = vals[jbest];
    best_x = grid[jbest];
  }
  double a = grid[std::max(jbest - 1, 0)], b = grid[std::min(jbest + 1, 4)];
  double x1 = b - kInvPhi * (b - a), x2 = a + kInvPhi * (b - a);
  v[k] = x1;
  double f1 = f(v);
  v[k] = x2;
  double f2 = f(v);
  for (int it = 0; it < golden_steps; ++it) {
    if (f1 > best) best = f1, best_x = x1;
    if (f2 > best) best = f2, best_x = x2;
    if (f1 >= f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - kInvPhi * (b - a);
      v[k] = x1;
      f1 = f(v);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + kInvPhi * (b - a);
      v[k] = x2;
      f2 = f(v);
    }
  }
  if (f1 > best) best = f1, best_x = x1;
  if (f2 > best) best = f2, best_x = x2;
  u[k] = best_x;
  return best;
}

const char* Location(const VectorXd& u) {
  int free = 0;
  for (Eigen::Index k = 0; k < u.size(); ++k)
    if (u[k] > 0.0 && u[k] < 1.0) ++free;
  if (u.size() == 0) return "nominal";
  if (free == 0) return "corner";
  if (free == 1) return "edge";
  if (free == static_cast<int>(u.size())) return "interior";
  return "face";
}

// kFull: corners, search, proof. kDecide: the same search, stopping at the first unstable
// corner, no proof. kQuick: corners and one sweep from the worst corner (the scan's predicate).
enum class Depth { kFull, kDecide, kQuick };

RobustExactResult AnalyzeOne(const RobustBox& box, const PhysicalGains& gains,
                             const RobustExactOptions& o, Depth depth = Depth::kFull) {
  const bool decide_only = depth != Depth::kFull;
  const RobustCoordinates coords(box, RobustCoordinates::Mode::kFrozen);
  const int p = coords.size();
  Evaluator f{box, gains, coords};
  RobustExactResult r;
  r.parameters = p;
  const double N = 6.0 * box.n();
  if (p > 30 || std::ldexp(N * N * N, p) > kMaxExactWork) {
    r.spectral_abscissa = std::numeric_limits<double>::infinity();  // decides "not stable"
    r.worst = coords.Frozen(VectorXd::Zero(p));
    r.worst_location = "not searched";
    r.note = "the box has 2^" + std::to_string(p) + " corners of a " + std::to_string(6 * box.n()) +
             "-state loop: beyond the work limit, undecided";
    return r;
  }
  // Corners, then coordinate ascent from the two worst corners and the centre.
  struct Start {
    VectorXd u;
    double value;
  };
  std::vector<Start> corners;
  const long count = 1L << p;
  corners.reserve(static_cast<std::size_t>(count));
  for (long c = 0; c < count; ++c) {
    VectorXd u = coords.Corner(c);
    const double a = f(u);
    corners.push_back({u, a});
    if (decide_only && !(a < 0.0)) {
      r.spectral_abscissa = a;
      r.evaluations = f.evaluations;
      return r;
    }
  }
  std::sort(corners.begin(), corners.end(),
            [](const Start& x, const Start& y) { return x.value > y.value; });
  Start best = corners.front();
  if (p > 0 && o.sweeps > 0) {
    std::vector<Start> starts = {corners[0]};
    if (depth != Depth::kQuick) {
      if (corners.size() > 1) starts.push_back(corners[1]);
      VectorXd centre = VectorXd::Constant(p, 0.5);
      starts.push_back({centre, f(centre)});
    }
    const int sweeps = depth == Depth::kQuick ? 1 : o.sweeps;
    for (Start s : starts) {
      for (int sweep = 0; sweep < sweeps; ++sweep) {
        const double before = s.value;
        for (int k = 0; k < p; ++k) s.value = LineMax(f, s.u, s.value, k, o.golden_steps);
        if (!(s.value > before + 1e-12 * std::abs(before))) break;
      }
      if (s.value > best.value) best = s;
    }
  }
  r.spectral_abscissa = best.value;
  r.evaluations = f.evaluations;
  if (decide_only) return r;
  r.worst = coords.Frozen(best.u);
  r.worst_location = Location(best.u);
  // The worst point proved on the loop's enclosed matrix (the reduced loop as well at a
  // vanishing lag: the enclosed matrix's leading 5n×5n block).
  const EnclosedMatrix We = EnclosedRobustLoopMatrix(box, gains, r.worst);
  HurwitzVerdict v;
  if (We.mid.size()) v = VerifyHurwitz(We);
  if (coords.AtVanishingLag(best.u) && v.stable() && We.mid.size()) {
    const Eigen::Index m = 5 * box.n();
    v = VerifyHurwitz(EnclosedMatrix{We.mid.topLeftCorner(m, m), We.rad.topLeftCorner(m, m)});
    if (v.stable()) r.worst.tau = coords.WithVanishingLag(best.u, r.worst.tau);
  } else if (coords.AtVanishingLag(best.u)) {
    r.worst.tau = coords.WithVanishingLag(best.u, r.worst.tau);
  }
  r.worst_verdict = v.decision;
  r.stable = false;
  if (best.value < 0.0 && v.stable()) {
    // The search found nothing unstable: the box is stable only where the covering proves it.
    const internal::RobustCover cover = internal::CoverRobustBox(box, gains, o.max_cells, o.stop);
    r.cells = cover.cells;
    r.uncovered_share = cover.uncovered_share;
    r.stable = cover.covered;
    if (cover.covered)
      r.proof = "branch_and_bound";
    else
      r.proof_note = cover.note;
  }
  return r;
}

}  // namespace

std::string RobustExactOptions::Validate() const {
  return internal::FirstError(
      {internal::IntegerRangeError("robust.sweeps", sweeps, 0, 100),
       internal::IntegerRangeError("robust.max_cells", max_cells, 1, 1000000),
       internal::IntegerRangeError("robust.golden_steps", golden_steps, 0, 100)});
}

RobustExactResult AnalyzeRobustExact(const RobustBox& box, const PhysicalGains& gains,
                                     const RobustExactOptions& options) {
  ValidateRobustBox(box);
  internal::CheckGainsMatchPlant(gains.n(), box.n());
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  // Coupled axes that are modal: the same fixed points, the same parameters (robust_loop.h).
  if (const std::optional<RobustBox> modal = ModalBox(box, gains))
    return AnalyzeRobustExact(*modal, gains, options);
  if (!box.decoupled() || box.n() == 1) return AnalyzeOne(box, gains, options);
  // Independent axes: the worst axis decides; the worst point collects every axis's.
  const int n = box.n();
  RobustExactResult out;
  out.stable = true;
  out.spectral_abscissa = -std::numeric_limits<double>::infinity();
  out.worst.s = out.worst.tau = out.worst.friction = out.worst.secant = out.worst.slope =
      VectorXd::Zero(n);
  out.worst_verdict = HurwitzVerdict::Decision::kStable;
  double covered_share = 1.0;  // the product of the axes' covered shares
  for (int i = 0; i < n; ++i) {
    const RobustExactResult a = AnalyzeOne(box.Axis(i), AxisGains(gains, i), options);
    out.worst.s[i] = a.worst.s[0];
    out.worst.tau[i] = a.worst.tau[0];
    out.worst.friction[i] = a.worst.friction[0];
    out.worst.secant[i] = a.worst.secant[0];
    out.worst.slope[i] = a.worst.slope[0];
    out.parameters += a.parameters;
    out.evaluations += a.evaluations;
    out.stable = out.stable && a.stable;
    out.cells += a.cells;
    covered_share *= 1.0 - a.uncovered_share;
    if (out.proof_note.empty()) out.proof_note = a.proof_note;
    if (a.spectral_abscissa > out.spectral_abscissa) {
      out.spectral_abscissa = a.spectral_abscissa;
      out.worst_location = a.worst_location;
      out.worst_verdict = a.worst_verdict;
    }
  }
  out.uncovered_share = 1.0 - covered_share;
  if (out.stable) out.proof = "branch_and_bound";
  return out;
}

namespace {

// max_θ α(ω, θ) < 0 at the given depth, per axis for decoupled axes.
struct BoxStable {
  const RobustBox& box;
  const ScaledGains& gains;
  const RobustExactOptions& options;
  std::vector<RobustBox> axes;
  int evaluations = 0;
  BoxStable(const RobustBox& b, const ScaledGains& g, const RobustExactOptions& o)
      : box(b), gains(g), options(o) {
    if (box.decoupled() && box.n() > 1)
      for (int i = 0; i < box.n(); ++i) axes.push_back(box.Axis(i));
  }
  bool operator()(double omega, Depth depth) {
    ++evaluations;
    ScaledGains g = gains;
    g.omega = omega;
    const PhysicalGains p = ToPhysical(g);
    if (axes.empty()) return AnalyzeOne(box, p, options, depth).spectral_abscissa < 0.0;
    for (std::size_t i = 0; i < axes.size(); ++i)
      if (!(AnalyzeOne(axes[i], AxisGains(p, static_cast<int>(i)), options, depth)
                .spectral_abscissa < 0.0))
        return false;
    return true;
  }
};

// Sub-boxes one covering of the proof of a robust ω set may verify (a failing covering
// costs its whole budget).
constexpr int kSetCoverCells = 256;
// Coverings a robust ω interval may try (cells of ω and the backed-off ends).
constexpr int kSetCoverCalls = 48;

// Whether every fixed point of the box is proved Hurwitz at these gains: the covering of
// robust_cover.h, per axis for independent axes.
bool CoveredAt(const RobustBox& box, const PhysicalGains& p, int max_cells,
               const std::function<bool()>& stop) {
  // Only whether it is covered matters here: each covering ends once it cannot succeed.
  if (!box.decoupled() || box.n() == 1)
    return internal::CoverRobustBox(box, p, max_cells, stop, true).covered;
  for (int i = 0; i < box.n(); ++i)
    if (!internal::CoverRobustBox(box.Axis(i), AxisGains(p, i), max_cells, stop, true).covered)
      return false;
  return true;
}

// The cell [x, y] of ω proved at every point. Only ωT matters here (no friction or
// compensation slope): the loop at ω' with the lag T is ω'·S⁻¹(Â − (ω'T)⁻¹E)S
// (RobustBox::nested_in_omega), with the stability of the loop at y with the lag (ω'/y)·T.
// So the box at y with its lags widened to [(x/y)·T_lo, T_hi] holds every ω' ∈ [x, y], and
// one covering of it proves the cell.
bool CellCovered(const RobustBox& box, const ScaledGains& gains, double x, double y,
                 const std::function<bool()>& stop) {
  RobustBox wide = box;
  wide.T_lo = box.T_lo * (x / y);
  ScaledGains g = gains;
  g.omega = y;
  try {
    return CoveredAt(wide, ToPhysical(g), kSetCoverCells, stop);
  } catch (const std::exception&) {  // a covering that cannot be formed proves nothing
    return false;
  }
}

// A point proved not robustly stable: the search's worst point proved unstable.
bool ProvedUnstableAt(const RobustBox& box, const ScaledGains& gains, double omega,
                      const RobustExactOptions& o) {
  ScaledGains g = gains;
  g.omega = omega;
  const PhysicalGains p = ToPhysical(g);
  const auto unstable = [&](const RobustBox& b, const PhysicalGains& q) {
    RobustExactResult r = AnalyzeOne(b, q, o, Depth::kDecide);
    if (!(r.spectral_abscissa > 0.0)) return false;
    return AnalyzeOne(b, q, o, Depth::kFull).worst_verdict == HurwitzVerdict::Decision::kUnstable;
  };
  if (!box.decoupled() || box.n() == 1) return unstable(box, p);
  for (int i = 0; i < box.n(); ++i)
    if (unstable(box.Axis(i), AxisGains(p, i))) return true;
  return false;
}

// Proves each interval of a robust exact ω set (found by the search) at every point, where
// only ωT matters. The search's ends lie within `tol` of the edge, where no covering
// succeeds, so the top cell [0.95·b', b'] is tried at b' = b·(1 − f), f = 1e-3, 1e-2, 1e-1
// (a box that cannot be proved costs 3·kSetCoverCells sub-boxes), the bottom end likewise,
// and the cells
// between, each wider than the one above it, are bisected where one fails. Each end's
// outside point is then proved unstable (from the search's end outward). An interval so
// proved gets kInteriorByCovering, its proved ends, and `verified` with the bracket from
// proved stable to proved unstable; one that is not keeps the search's ends, unproved.
void ProveRobustSet(IntervalSet& set, const RobustBox& box, const ScaledGains& gains,
                    const LogScanOptions& scan, const RobustExactOptions& o) {
  if (!o.prove_sets) return;
  if (!box.friction_lo.isZero(0.0) || !box.friction_hi.isZero(0.0) ||
      !box.compensation_lo.isZero(0.0) || !box.compensation_hi.isZero(0.0))
    return;
  const double tol = scan.relative_tolerance;
  const auto stopped = [&] { return o.stop && o.stop(); };
  const double backoff[] = {1e-3, 1e-2, 1e-1};
  constexpr double kEndCell = 0.95;  // the end cells' width ratio
  // Every lag's range from 0 (the default box): the box at y holds the loop at every
  // ω' ≤ y (CellCovered with x → 0), so a covered top cell proves all of (0, y]. There the
  // widest back-off is tried first: where it fails the interval stays unproved without the
  // two nearer tries (each failing covering costs kSetCoverCells sub-boxes, and a 5-axis
  // box's cost minutes); where it holds, the nearer ones are tried as before.
  const bool from_zero_lag = box.T_lo.isZero(0.0);
  for (Interval& found : set.intervals) {
    Interval iv = found;  // the proved interval, kept only where the proof completes
    const bool lo_end = !iv.lo_at_range_start && iv.lo > scan.lo;
    const double a0 = std::max(iv.lo, scan.lo), b0 = iv.hi ? *iv.hi : scan.hi;
    double a = a0, b = b0;
    bool ends = true;
    if (iv.hi) {  // the top end backed off; an open end must hold where it is
      ends = false;
      bool widest_covered = false;
      if (from_zero_lag) {
        const double f = backoff[2], y = b0 * (1.0 - f), x = std::max(a0, kEndCell * y);
        if (y > a0) {
          if (stopped()) return;
          if (!(widest_covered = CellCovered(box, gains, x, y, o.stop))) continue;
        }
      }
      for (const double f : backoff) {
        const double y = b0 * (1.0 - f), x = std::max(a0, kEndCell * y);
        if (y <= a0) break;
        if (stopped()) return;
        if ((ends = (widest_covered && f == backoff[2]) || CellCovered(box, gains, x, y, o.stop))) {
          b = x;  // proved down to x; the interval's end is y
          iv.hi = y;
          break;
        }
      }
    }
    if (ends && lo_end) {
      ends = false;
      for (const double f : backoff) {
        const double x = a0 * (1.0 + f), y = std::min(b, x / kEndCell);
        if (x >= b) break;
        if (stopped()) return;
        if ((ends = CellCovered(box, gains, x, y, o.stop))) {
          a = y;
          iv.lo = x;
          break;
        }
      }
    }
    if (!ends) continue;
    // The cells between, from the top: ratios 0.9, 0.8, 0.6, then the rest (none where the
    // lags range from 0: the top cell proved them).
    std::vector<std::pair<double, double>> todo;  // cells left to prove, in log ω
    if (from_zero_lag && iv.hi) b = a;
    for (double r : {0.9, 0.8, 0.6}) {
      if (b <= a) break;
      const double x = std::max(a, r * b);
      todo.push_back({x, b});
      b = x;
    }
    if (b > a) todo.push_back({a, b});
    bool covered = true;
    int calls = 0;
    while (!todo.empty() && covered) {
      const auto [x, y] = todo.back();
      todo.pop_back();
      if (stopped()) return;
      if (calls++ >= kSetCoverCalls) {
        covered = false;
      } else if (!CellCovered(box, gains, x, y, o.stop)) {
        if (y / x < 1.0 + 1e-6) covered = false;
        const double m = std::sqrt(x * y);
        todo.push_back({x, m});
        todo.push_back({m, y});
      }
    }
    if (!covered) continue;
    iv.interior = kInteriorByCovering;
    iv.interior_from = 0.0;
    // The outside points, proved unstable from the search's ends outward.
    const auto outside = [&](double e, double dir) -> std::optional<double> {
      for (double f = tol; f <= 0.1; f *= 100.0) {
        if (stopped()) return std::nullopt;
        const double out = dir > 0 ? e * (1.0 + f) : e / (1.0 + f);
        if (ProvedUnstableAt(box, gains, out, o)) return out;
      }
      return std::nullopt;
    };
    double bracket = tol;
    bool verified = true;
    if (iv.hi) {
      iv.hi_outside = outside(b0, 1.0);
      verified = verified && iv.hi_outside.has_value();
      if (iv.hi_outside) bracket = std::max(bracket, (*iv.hi_outside - *iv.hi) / *iv.hi_outside);
    }
    if (lo_end) {
      iv.lo_outside = outside(a0, -1.0);
      verified = verified && iv.lo_outside.has_value();
      if (iv.lo_outside) bracket = std::max(bracket, (iv.lo - *iv.lo_outside) / iv.lo);
    }
    iv.verified = verified;
    iv.bracket = bracket;
    found = iv;
  }
}

void CheckArguments(const RobustBox& box, const LogScanOptions& scan,
                    const RobustExactOptions& options) {
  ValidateRobustBox(box);
  if (std::string e = scan.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
}

}  // namespace

IntervalSet RobustExactOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                      const LogScanOptions& scan,
                                      const RobustExactOptions& options) {
  CheckArguments(box, scan, options);
  if (const std::optional<RobustBox> modal = ModalBox(box, gains))  // robust_loop.h
    return RobustExactOmegaIntervals(*modal, gains, scan, options);
  if (!box.nested_in_omega()) return RobustExactOmegaIntervalsByScan(box, gains, scan, options);
  // The set is an interval (0, ω_r) (RobustBox::nested_in_omega): the full search at the
  // range ends, then bisection in log ω between them. Where the search finds the range start
  // unstable the scan answers: that would make the set empty, but at extreme scales (κ = 1e-4
  // from ω = 1e-6) the search is not reliable there and the scan finds slivers above it.
  BoxStable stable(box, gains, options);
  auto full = [&](double w) { return stable(w, Depth::kDecide); };
  if (!full(scan.lo)) return RobustExactOmegaIntervalsByScan(box, gains, scan, options);
  IntervalSet set;
  set.range_lo = scan.lo;
  set.range_hi = scan.hi;
  Interval iv;
  iv.lo = scan.lo;
  iv.lo_at_range_start = true;
  if (!full(scan.hi)) iv.hi = BisectLog(full, scan.lo, scan.hi, scan.relative_tolerance);
  set.intervals.push_back(iv);
  set.evaluations = stable.evaluations;
  ProveRobustSet(set, box, gains, scan, options);
  return set;
}

IntervalSet RobustExactOmegaIntervalsByScan(const RobustBox& box, const ScaledGains& gains,
                                            const LogScanOptions& scan,
                                            const RobustExactOptions& options) {
  CheckArguments(box, scan, options);
  BoxStable stable(box, gains, options);
  // Scan with the quick search, then move every end inward with the full search until it
  // holds there (an interior worst point the quick search missed lowers the end).
  IntervalSet set = FindIntervalsLog([&](double w) { return stable(w, Depth::kQuick); }, scan);
  const double step = std::pow(10.0, 1.0 / scan.points_per_decade);
  auto full = [&](double w) { return stable(w, Depth::kDecide); };
  std::vector<Interval> kept;
  for (Interval iv : set.intervals) {
    const double top = iv.hi ? *iv.hi : scan.hi;
    double a = iv.lo_at_range_start || iv.lo == 0.0 ? std::max(iv.lo, scan.lo) : iv.lo;
    double b = top;
    // Inward from the upper end: find a full-stable point, bisect the bracket.
    if (!full(b)) {
      double x = b;
      bool found = false;
      while (x / step >= a) {
        x /= step;
        if (full(x)) {
          found = true;
          break;
        }
      }
      if (!found) continue;  // the quick search's interval holds no fully stable point
      b = BisectLog(full, x, b, scan.relative_tolerance);
      iv.hi = b;
    }
    if (!full(a)) {
      double x = a;  // unstable at x0 = a, stable at the first grid point x above it
      while (!full(x) && x * step <= b) x *= step;
      double out_pt = x / step, in_pt = x;
      while (in_pt - out_pt > scan.relative_tolerance * in_pt) {
        const double mid = std::sqrt(in_pt * out_pt);
        (full(mid) ? in_pt : out_pt) = mid;
      }
      iv.lo = in_pt;
      iv.lo_at_range_start = false;
    }
    kept.push_back(iv);
  }
  set.intervals = std::move(kept);
  set.evaluations = stable.evaluations;
  ProveRobustSet(set, box, gains, scan, options);
  return set;
}

std::optional<IntervalSet> RobustExactFromNominal(const RobustBox& box, const Plant& plant,
                                                  DisturbanceCompensation w_c,
                                                  const IntervalSet& nominal,
                                                  const LogScanOptions& scan) {
  return RobustExactFromNominal(box, plant, w_c, nominal, scan, nullptr);
}

std::optional<IntervalSet> RobustExactFromNominal(const RobustBox& box, const Plant& plant,
                                                  DisturbanceCompensation w_c,
                                                  const IntervalSet& nominal,
                                                  const LogScanOptions& scan,
                                                  const ScaledGains* gains) {
  ValidateRobustBox(box);
  if (std::string e = scan.Validate(); !e.empty()) throw std::invalid_argument(e);
  const int n = box.n();
  if (gains) internal::CheckGainsMatchPlant(gains->n(), n);
  // Decoupled axes, or coupled ones that are modal (robust_loop.h): per axis in x̃ = B0⁻¹x.
  const bool independent = n == 1 || box.decoupled() || (gains && ModalBox(box, *gains));
  if (plant.n() != n || box.w_c != w_c || !independent) return std::nullopt;
  const bool nominal_box = (box.s_lo.array() == 1.0).all() && (box.s_hi.array() == 1.0).all() &&
                           box.B_ref == plant.B && box.B_model == plant.B_model &&
                           (box.T_lo.array() == 0.0).all() && box.T_hi == plant.T &&
                           box.friction_lo.isZero(0.0) && box.friction_hi.isZero(0.0) &&
                           box.compensation_lo.isZero(0.0) && box.compensation_hi.isZero(0.0);
  if (!nominal_box || nominal.empty() || nominal.intervals.front().lo != 0.0) return std::nullopt;
  IntervalSet out;
  out.range_lo = scan.lo;
  out.range_hi = scan.hi;
  Interval iv = nominal.intervals.front();
  if (iv.hi && *iv.hi < scan.lo) return out;
  iv.lo = scan.lo;
  iv.lo_at_range_start = true;
  iv.lo_outside.reset();
  iv.interior = iv.interior.empty() ? std::string_view() : kInteriorByScaling;
  out.intervals.push_back(iv);
  return out;
}

}  // namespace adrcert
