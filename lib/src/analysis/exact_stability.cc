#include "adrcert/analysis/exact_stability.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "../numerics/hurwitz_crossings.h"
#include "modal_axes.h"
#include "adrcert/common/fields.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"

namespace adrcert {

namespace {

using Eigen::MatrixXd;

// The families whose stability changes only at crossings (docs/theory.md §13): in the coordinates
// of InterconnectionMatrix, [x1 x2 u ẑ1 ẑ2 ẑ3] (blocks of n), a matrix X(x) = Â0 + x⁻¹Â1
// with the stability of the loop at x.
//  - kOmega: with S(ω) = diag(1, ω⁻¹, ω⁻², 1, ω⁻¹, ω⁻²) (per block) every entry of
//    S M(ω) S⁻¹ carries one factor ω but the lag's τ-terms in the u rows (the ωT scaling of
//    docs/theory.md §3; robust_certified_edge.cc writes it out for the robust loop), so
//    X(ω) = S M(ω) S⁻¹/ω, a positive multiple of a similar matrix.
//  - kLag: the lags scaled by x enter only as x⁻¹T⁻¹ in the u rows: X(x) = M(x).
// Â0, Â1 are read off at x = 1 and 2 and the identity is checked at x = 0.1 and 10;
// std::nullopt where it does not hold (to 1e-11 of the norms).
enum class FamilyKind { kScan, kOmega, kLag };

// VerifyHurwitz on the loop's enclosed matrix (interconnection.h): undecided where B0 cannot
// be inverted in double precision.
HurwitzVerdict VerifyEnclosed(const EnclosedMatrix& M) {
  if (M.mid.size() == 0) return {};
  return VerifyHurwitz(M);
}
// The bialternate pencil has N(N − 1)/2 rows (N = 6n): 153 at n = 3 (a QZ of ~20 ms), 276 at
// n = 4 (~75 ms for the set), the most the commands take; beyond (the library's exact
// analysis alone), the scan answers and the interior is reported undecided.
constexpr int kMaxCrossingAxes = 4;
struct OmegaFreeFamily {
  MatrixXd A0, A1;
};
template <class MatrixAt>
std::optional<OmegaFreeFamily> OmegaFree(const MatrixAt& matrix, FamilyKind kind) {
  auto scaled = [&](double w) -> MatrixXd {
    const MatrixXd M = matrix(w);
    if (kind == FamilyKind::kLag) return M;
    if (M.rows() % 6 != 0) return {};
    const Eigen::Index n = M.rows() / 6;
    Eigen::VectorXd d(M.rows());
    const double f[6] = {1.0, 1.0 / w, 1.0 / (w * w), 1.0, 1.0 / w, 1.0 / (w * w)};
    for (int b = 0; b < 6; ++b) d.segment(b * n, n).setConstant(f[b]);
    return d.asDiagonal() * M * d.cwiseInverse().asDiagonal() / w;
  };
  const MatrixXd a = scaled(1.0), b = scaled(2.0);
  if (a.size() == 0 || !a.allFinite() || !b.allFinite()) return std::nullopt;
  OmegaFreeFamily f{MatrixXd(), 2.0 * (a - b)};
  f.A0 = a - f.A1;
  for (double w : {0.1, 10.0}) {
    const MatrixXd m = scaled(w);
    const double tol = 1e-11 * (f.A0.norm() + f.A1.norm() / w);
    if (!m.allFinite() || (m - f.A0 - f.A1 / w).norm() > tol) return std::nullopt;
  }
  return f;
}

// The stable set from the crossings of the family: eig M(ω) = ω·eig(Â0 + μÂ1), μ = 1/ω, so
// stability changes only at the candidates of internal::HurwitzCrossingCandidates; each
// piece between them is decided at its geometric midpoint by the spectral abscissa. A
// coarse scan (4 points a decade, by the Routh–Hurwitz test of the family) must agree with
// the pieces away from their ends, else std::nullopt (the scan answers). Same conventions as
// FindIntervalsLog (ends inside the range, lo_at_range_start, an open top).
template <class MatrixAt, class VerifyAt>
std::optional<IntervalSet> StableSetByCrossings(const MatrixAt& matrix, const VerifyAt& verify,
                                                const LogScanOptions& options, FamilyKind kind,
                                                bool* no_crossing_below) {
  const std::optional<OmegaFreeFamily> f = OmegaFree(matrix, kind);
  if (!f) return std::nullopt;
  // Below the range (μ > 1/lo): the verdict on each piece between the candidates, decided
  // at one point of it on the ω-free family; stable on every piece proves (0, lo] stable.
  {
    const std::optional<std::vector<double>> below = internal::HurwitzCrossingCandidates(
        f->A0, f->A1, 1.0 / options.lo, std::numeric_limits<double>::max());
    std::vector<double> mu{1.0 / options.lo};
    for (double m : below.value_or(std::vector<double>{}))
      if (m > mu.back() * (1.0 + 1e-12)) mu.push_back(m);
    bool all_stable = below.has_value();
    for (std::size_t k = 0; k < mu.size() && all_stable; ++k) {
      const double at = k + 1 < mu.size() ? std::sqrt(mu[k] * mu[k + 1]) : 10.0 * mu[k];
      // Each piece proved at one point, on the loop's own matrix there (x = 1/μ).
      all_stable = SpectralAbscissa(f->A0 + at * f->A1) < 0.0 &&
                   std::isfinite(1.0 / at) && 1.0 / at > 0.0 &&
                   verify(1.0 / at).stable();
    }
    *no_crossing_below = all_stable;
  }
  IntervalSet set;
  set.range_lo = options.lo;
  set.range_hi = options.hi;
  std::vector<double> ends{options.lo};
  const std::optional<std::vector<double>> candidates =
      internal::HurwitzCrossingCandidates(f->A0, f->A1, 1.0 / options.hi, 1.0 / options.lo);
  if (!candidates) return std::nullopt;  // not known complete: the scan answers
  const std::vector<double>& mu = *candidates;
  for (auto it = mu.rbegin(); it != mu.rend(); ++it)
    if (1.0 / *it > ends.back() * (1.0 + 1e-12)) ends.push_back(1.0 / *it);
  if (ends.back() >= options.hi * (1.0 - 1e-12)) ends.pop_back();
  ends.push_back(options.hi);
  auto stable = [&](double w) {
    ++set.evaluations;
    return SpectralAbscissa(matrix(w)) < 0.0;
  };
  // The grid's check by the Routh–Hurwitz test on the ω-free family (a third of an eigenvalue
  // solve), the eigenvalues where it cannot say.
  auto fast_stable = [&](double w) {
    ++set.evaluations;
    if (const std::optional<bool> r = internal::RouthHurwitzStable(f->A0 + f->A1 / w)) return *r;
    return SpectralAbscissa(matrix(w)) < 0.0;
  };
  std::vector<char> piece(ends.size() - 1);
  for (std::size_t i = 0; i + 1 < ends.size(); ++i)
    piece[i] = stable(std::sqrt(ends[i] * ends[i + 1]));
  const double decades = std::log10(options.hi / options.lo);
  const int grid = std::max(2, static_cast<int>(std::ceil(4.0 * decades)));
  std::size_t k = 0;
  for (int g = 0; g <= grid; ++g) {
    const double x = options.lo * std::pow(options.hi / options.lo, static_cast<double>(g) / grid);
    while (k + 2 < ends.size() && x >= ends[k + 1]) ++k;
    const bool near_end =
        std::abs(x - ends[k]) <= 1e-6 * x || std::abs(x - ends[k + 1]) <= 1e-6 * x;
    if (!near_end && fast_stable(x) != static_cast<bool>(piece[k])) return std::nullopt;
  }
  // The verdict is constant on each piece: one proved point proves the piece; an interval
  // with a piece the proof does not decide keeps its interior undecided.
  const auto piece_proved = [&](std::size_t i) {
    return verify(std::sqrt(ends[i] * ends[i + 1])).stable();
  };
  for (std::size_t i = 0; i < piece.size(); ++i) {
    if (!piece[i]) continue;
    bool proved = piece_proved(i);
    if (i > 0 && piece[i - 1]) {  // a candidate that crosses nothing: one interval
      proved = proved && verify(ends[i]).stable();  // and the candidate itself
      if (i + 1 == piece.size())
        set.intervals.back().hi.reset();
      else
        set.intervals.back().hi = ends[i + 1];
      if (!proved) set.intervals.back().interior = {};
      continue;
    }
    Interval iv;
    iv.lo = ends[i];
    iv.lo_at_range_start = i == 0;
    if (i + 1 < piece.size()) iv.hi = ends[i + 1];
    if (proved) iv.interior = kInteriorByCrossings;
    set.intervals.push_back(iv);
  }
  return set;
}

// The stable set of a one-parameter family of closed-loop matrices: from its crossings where
// the ωT scaling gives them (one axis), else a double-precision scan of the spectral
// abscissa; the lo = 0 limit when the first point is stable and the reduced loop is proved
// Hurwitz (singular perturbation ωT → 0, docs/theory.md §3), then every interval re-decided and its
// ends bracketed by VerifyHurwitz.
template <class MatrixAt, class VerifyAt>
IntervalSet VerifiedStableSet(const MatrixAt& matrix, const VerifyAt& verify,
                              const LogScanOptions& options, bool reduced_loop_hurwitz,
                              FamilyKind family) {
  std::optional<IntervalSet> by_crossings;
  bool no_crossing_below = false;
  if (family != FamilyKind::kScan)
    by_crossings = StableSetByCrossings(matrix, verify, options, family, &no_crossing_below);
  IntervalSet set =
      by_crossings
          ? std::move(*by_crossings)
          : FindIntervalsLog([&](double x) { return SpectralAbscissa(matrix(x)) < 0.0; }, options);
  if (!set.empty() && set.intervals.front().lo_at_range_start && reduced_loop_hurwitz) {
    set.intervals.front().lo = 0.0;
    set.intervals.front().lo_at_range_start = false;
    // (0, lo) is proved only where every piece below the range is decided stable; else the
    // proof covers the searched part (the ωT → 0 limit is the reduced loop's, not a proof
    // of the points between).
    if (!no_crossing_below) set.intervals.front().interior_from = options.lo;
  }
  VerifyIntervals(
      set, [&](double x) { return AsVerified(verify(x)); },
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
  out.verdict = VerifyEnclosed(EnclosedInterconnectionMatrix(plant, gains, wc)).decision;
  return out;
}

bool ReducedLoopIsHurwitz(const Plant& plant, const PhysicalGains& gains,
                          DisturbanceCompensation wc) {
  return VerifyEnclosed(EnclosedReducedInterconnectionMatrix(plant, gains, wc)).stable();
}

namespace {
// a ∩ b of two verified sets of the same range. An end comes from the set it bounds (with its
// outside point, which is unstable for the whole loop when it is for one axis); an interval
// is verified, and its interior proved, only where both sets' are.
IntervalSet Intersect(const IntervalSet& a, const IntervalSet& b) {
  IntervalSet out;
  out.range_lo = a.range_lo;
  out.range_hi = a.range_hi;
  out.evaluations = a.evaluations + b.evaluations;
  out.undecided = a.undecided + b.undecided;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Interval& x : a.intervals)
    for (const Interval& y : b.intervals) {
      const double xh = x.hi.value_or(kInf), yh = y.hi.value_or(kInf);
      const Interval& from_lo = x.lo >= y.lo ? x : y;
      const Interval& from_hi = xh <= yh ? x : y;
      if (!(from_lo.lo < from_hi.hi.value_or(kInf))) continue;
      Interval iv = from_lo;
      iv.hi = from_hi.hi;
      iv.hi_outside = from_hi.hi_outside;
      iv.verified = x.verified && y.verified && !x.interior.empty() && !y.interior.empty();
      iv.bracket = std::max(x.bracket, y.bracket);
      iv.interior = x.interior.empty() || y.interior.empty() ? std::string_view()
                    : x.interior == y.interior ? x.interior
                                               : kInteriorByCrossings;
      iv.interior_from = std::max(x.interior_from, y.interior_from);
      out.intervals.push_back(iv);
    }
  return out;
}

IntervalSet StableOmegaSet(const Plant& plant, const ScaledGains& gains, DisturbanceCompensation wc,
                           const LogScanOptions& options, bool by_crossings);

// Coupled axes beyond kMaxCrossingAxes whose law cancels B exactly with the same gains on
// every axis are independent one-axis loops with B = 1 in x̃ = B0⁻¹x (docs/theory.md §11,
// "modal axes"; ModalBox): the set is the intersection of the distinct lags' one-axis sets,
// each with its crossing proof. std::nullopt where that does not apply.
std::optional<IntervalSet> ModalStableOmegaSet(const Plant& plant, const ScaledGains& gains,
                                               DisturbanceCompensation wc,
                                               const LogScanOptions& options, bool by_crossings) {
  const int n = plant.n();
  if (!by_crossings || n <= kMaxCrossingAxes || !internal::ModalPlant(plant, gains))
    return std::nullopt;
  std::vector<double> lags(plant.T.data(), plant.T.data() + n);
  std::sort(lags.begin(), lags.end());
  lags.erase(std::unique(lags.begin(), lags.end()), lags.end());
  const ScaledGains one = internal::OneAxisGains(gains, 0);
  std::optional<IntervalSet> out;
  for (const double T : lags) {
    const Plant axis = MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, T));
    IntervalSet s = StableOmegaSet(axis, one, wc, options, true);
    out = out ? Intersect(*out, s) : std::move(s);
  }
  return out;
}

IntervalSet StableOmegaSet(const Plant& plant, const ScaledGains& gains, DisturbanceCompensation wc,
                           const LogScanOptions& options, bool by_crossings) {
  if (std::optional<IntervalSet> modal =
          ModalStableOmegaSet(plant, gains, wc, options, by_crossings))
    return *modal;
  ScaledGains g = gains;
  auto matrix = [&](double omega) {
    g.omega = omega;
    return InterconnectionMatrix(plant, ToPhysical(g), wc);
  };
  ScaledGains gv = gains;
  auto verify = [&](double omega) {
    gv.omega = omega;
    return VerifyEnclosed(EnclosedInterconnectionMatrix(plant, ToPhysical(gv), wc));
  };
  ScaledGains g1 = gains;
  g1.omega = 1.0;
  return VerifiedStableSet(matrix, verify, options, ReducedLoopIsHurwitz(plant, ToPhysical(g1), wc),
                           by_crossings && plant.n() <= kMaxCrossingAxes ? FamilyKind::kOmega
                                                                         : FamilyKind::kScan);
}
}  // namespace

IntervalSet StableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                 DisturbanceCompensation wc, const LogScanOptions& options) {
  return StableOmegaSet(plant, gains, wc, options, true);
}

void CloseTailByCertificate(IntervalSet& exact, const IntervalSet& nested) {
  if (exact.empty() || nested.empty()) return;
  Interval& e = exact.intervals.front();
  const Interval& c = nested.intervals.front();
  if (e.lo != 0.0 || e.interior.empty() || !(e.interior_from > 0.0)) return;
  if (c.lo != 0.0 || c.interior != kInteriorByNestedCertificate) return;
  if (!c.hi || *c.hi >= e.interior_from) e.interior_from = 0.0;
}

IntervalSet StableOmegaIntervalsByScan(const Plant& plant, const ScaledGains& gains,
                                       DisturbanceCompensation wc, const LogScanOptions& options) {
  return StableOmegaSet(plant, gains, wc, options, false);
}

TimeConstantLimit MaxStableTimeConstant(const Plant& plant, const ScaledGains& gains,
                                        DisturbanceCompensation wc) {
  TimeConstantLimit out;
  // M(1, s·ωT): the loop at unit bandwidth with the lag scaled by s·ω (docs/theory.md §3).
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
  Plant pv = plant;
  auto verify = [&](double s) {
    pv.T = (s * w) * plant.T;
    return VerifyEnclosed(EnclosedInterconnectionMatrix(pv, p1, wc));
  };
  const IntervalSet set =
      VerifiedStableSet(matrix, verify, opt, ReducedLoopIsHurwitz(plant, p1, wc),
                        plant.n() <= kMaxCrossingAxes ? FamilyKind::kLag : FamilyKind::kScan);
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
  // No reported interval holds s = 1: "scenario_T_unstable" only where the scenario's loop
  // is proved unstable; else (an interval dropped as undecided, a verdict lost in rounding)
  // the limit is undecided.
  if (out.status == TimeConstantLimit::Status::kScenarioUnstable &&
      !verify(1.0).unstable())
    out.status = TimeConstantLimit::Status::kUndecided;
  return out;
}

std::string_view ToString(TimeConstantLimit::Status s) {
  // In declaration order: kFound, kStableThroughout, kScenarioUnstable, kUndecided.
  return NameByIndex(s, {"found", "stable_throughout_range", "scenario_T_unstable", "undecided"});
}

}  // namespace adrcert
