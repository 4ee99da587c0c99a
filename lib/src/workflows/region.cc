#include "adrcert/workflows/region.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/model/valid_ranges.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"
#include "common/check.h"
#include "numerics/subplex.h"

namespace adrcert {

std::string LogGrid::Validate(const std::string& name) const {
  using internal::Num;
  if (!(lo >= 1e-30 && lo <= 1e30))
    return name + ".lo = " + Num(lo) + ": expected a number in [1e-30, 1e30]";
  if (!(hi >= lo && hi <= 1e30))
    return name + ".hi = " + Num(hi) + ": expected a number >= lo (" + Num(lo) + ") and <= 1e30";
  if (std::string e = internal::IntegerRangeError(name + ".count", count, 1, 4096); !e.empty())
    return e;
  if (count > 1 && !(hi > lo))
    return name + ".hi = " + Num(hi) + ": expected hi > lo when count > 1";
  return {};
}

std::vector<double> LogGrid::Points() const {
  std::vector<double> p(count);
  for (int k = 0; k < count; ++k)
    p[k] = count == 1 ? lo : lo * std::pow(hi / lo, static_cast<double>(k) / (count - 1));
  return p;
}

std::string RegionOptions::Validate() const {
  using internal::Num;
  if (std::string e = omega.Validate("omega"); !e.empty()) return e;
  if (std::string e = kappa.Validate("kappa"); !e.empty()) return e;
  // The map's output counts in its budget: its points are held and printed whole.
  if (const double points = double(omega.count) * kappa.count; points > kMaxRegionPoints)
    return "kappa.count = " + std::to_string(kappa.count) + ": expected omega.count * " +
           "kappa.count <= " + Num(kMaxRegionPoints) + " grid points (got " +
           std::to_string(omega.count) + " * " + std::to_string(kappa.count) + " = " + Num(points) +
           "; each point is ~60 bytes of JSON and ~300 bytes of memory)";
  // Grids within the valid ω and κ ranges (model/valid_ranges.h).
  const std::tuple<const char*, double, NumberRule> ends[] = {
      {"omega.lo", omega.lo, ranges::kOmega},
      {"omega.hi", omega.hi, ranges::kOmega},
      {"kappa.lo", kappa.lo, ranges::kKappa},
      {"kappa.hi", kappa.hi, ranges::kKappa},
      {"kappa_search.lo", kappa_search_lo, ranges::kKappa},
      {"kappa_search.hi", kappa_search_hi, ranges::kKappa}};
  for (const auto& [name, x, rule] : ends)
    if (!rule.Accepts(x))
      return std::string(name) + " = " + Num(x) + ": expected " + rule.Expected();
  if (std::string e = internal::IntegerRangeError("threads", threads, 1, 256); !e.empty()) return e;
  if (!(kappa_search_lo > 0.0) || !(kappa_search_hi > kappa_search_lo) ||
      !std::isfinite(kappa_search_hi))
    return "kappa_search = " + Num(kappa_search_lo) + ":" + Num(kappa_search_hi) +
           ": expected LO:HI with 0 < LO < HI";
  for (double f : T_factors)
    if (!(f > 0.0) || !std::isfinite(f))
      return "T_factors = " + Num(f) + ": expected positive finite factors";
  return control.Validate();
}

namespace {
// The cells of one point's covering in the robust sampled map (as bandwidth's scan).
constexpr int kRegionSampledRobustCells = 256;
}  // namespace

RegionMap ComputeRegionMap(const Scenario& s, const RegionOptions& options) {
  bool defaulted = false;  // beyond 8 axes: the default budget where none is given
  const RunControl control = StagedRunControl(s, options.control, "region", &defaulted);
  ValidateScenario(s);
  if (const std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  RegionMap map;
  map.omega = options.omega.Points();
  map.kappa = options.kappa.Points();
  const int nw = static_cast<int>(map.omega.size()), nk = static_cast<int>(map.kappa.size());
  map.points.resize(static_cast<std::size_t>(nw) * nk);
  const bool applicable =
      s.plant.model_matches() && s.compensation.w_c == DisturbanceCompensation::kObserver;
  const std::optional<SampledLoop> sampled = SampledLoopOf(s);
  const RobustBox box = RobustBoxOf(s);
  if (options.sampled_robust && (!sampled || !s.uncertainty))
    throw std::invalid_argument(
        "sampled_robust = true: expected a scenario in sampled mode (simulation.mode "
        "\"sampled\") with an uncertainty box");
  if (options.sampled_robust && !SampledRobustExactNotApplicable(box).empty())
    throw std::invalid_argument(
        "sampled_robust = true: expected a box the sampled verdict "
        "models (" +
        SampledRobustExactNotApplicable(box) + ")");
  std::mutex mutex;
  Deadline deadline(control);
  // The certificate searches poll the budget before each Newton step: a κ row's set and a
  // point's margin cut by it keep only what they verified, and the row stops at its next
  // point (its points stay unset).
  CertificateSearchOptions search;
  search.stop = [&deadline] { return deadline.Passed(); };
  auto row = [&](int ik) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (deadline.Passed()) {
        map.termination = Termination::kTimeLimit;
        return;
      }
    }
    ScaledGains g = s.gains;
    g.kappa = map.kappa[ik];
    std::optional<QY1Family> family;
    std::optional<CertificateSearcher> searcher;
    IntervalSet certified;  // the row's optimized set: (0, ω_c] from one SDP
    if (applicable) {
      const ScaledLyapunovPair lp = SolveScaledLyapunov(g, s.weights);
      family.emplace(s.plant, g, lp.Pc, lp.Po);
      if (options.margins) searcher.emplace(s.plant, g, search);
      LogScanOptions scan;
      scan.lo = map.omega.front() / 1.01;
      scan.hi = map.omega.back() * 1.01;
      scan.relative_tolerance = 1e-8;
      const IntervalSet exact = StableOmegaIntervals(s.plant, g, s.compensation.w_c, scan);
      certified = OptimizedCertificateOmegaIntervals(s.plant, g, exact, scan, search);
    }
    auto in_certified = [&](double w) {
      for (const Interval& iv : certified.intervals)
        if (w >= iv.lo && (!iv.hi || w <= *iv.hi)) return true;
      return false;
    };
    for (int iw = 0; iw < nw; ++iw) {
      if (deadline.Passed()) {  // a row under way stops too: its remaining points stay unset
        std::lock_guard<std::mutex> lock(mutex);
        map.termination = Termination::kTimeLimit;
        return;
      }
      RegionPoint& p = map.points[static_cast<std::size_t>(ik) * nw + iw];
      p.computed = true;
      p.omega = g.omega = map.omega[iw];
      p.kappa = g.kappa;
      p.spectral_abscissa =
          SpectralAbscissa(InterconnectionMatrix(s.plant, ToPhysical(g), s.compensation.w_c));
      p.exact_stable = p.spectral_abscissa < 0.0;
      if (sampled) {
        p.sampled_spectral_radius =
            Eigenvalues(SampledLoopMatrix(s.plant, ToPhysical(g), s.compensation.w_c, *sampled))
                .cwiseAbs()
                .maxCoeff();
        p.sampled_stable = *p.sampled_spectral_radius < 1.0;
        if (options.sampled_robust) {
          SampledRobustOptions o;
          o.max_cells = kRegionSampledRobustCells;
          o.control.cancel = [&deadline] { return deadline.Passed(); };
          const SampledRobustExact r = AnalyzeSampledRobustExact(box, ToPhysical(g), *sampled, o);
          if (r.outcome.termination == Termination::kTimeLimit) {  // unset, as the rest
            p.computed = false;
            std::lock_guard<std::mutex> lock(mutex);
            map.termination = Termination::kTimeLimit;
            return;
          }
          p.sampled_robust = r.outcome.verdict;
        }
      }
      if (!applicable) continue;
      const Eigen::MatrixXd Q = family->Evaluate(p.omega);
      p.paper_lambda_min = SymmetricLambdaMin(Q);
      p.paper_certified = CheckPositiveDefinite(Q).positive_definite;
      if (!p.exact_stable) continue;  // no certificate can exist (Lyapunov)
      p.optimized_certified = in_certified(p.omega);
      if (searcher) p.optimized_margin = searcher->Optimize(p.omega).margin;
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++map.rows_done;
    deadline.Report(map.rows_done, nk);
  };
  const int threads = std::min(options.threads, nk);
  std::vector<std::thread> pool;
  std::vector<std::exception_ptr> errors(threads);
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      try {
        for (int ik = t; ik < nk; ik += threads) row(ik);
      } catch (...) {
        errors[t] = std::current_exception();
      }
    });
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return map;
}

namespace {
// Exact and certified ω_max for a scenario at κ (default scan, 8 points per decade and
// 1e-6 relative bisection for the certificate set). `stop` (may be empty) cuts the
// certificate search, which then keeps what it verified.
std::pair<std::optional<double>, std::optional<double>> OmegaMaxPair(
    const Scenario& s, double kappa, const std::function<bool()>& stop = {}) {
  ScaledGains g = s.gains;
  g.kappa = kappa;
  const LogScanOptions scan;
  const IntervalSet exact = StableOmegaIntervals(s.plant, g, s.compensation.w_c, scan);
  std::optional<double> ex = exact.empty() ? std::nullopt : exact.sup();
  if (!s.plant.model_matches() || s.compensation.w_c != DisturbanceCompensation::kObserver)
    return {ex, std::nullopt};
  LogScanOptions coarse = scan;
  coarse.points_per_decade = 8;
  coarse.relative_tolerance = 1e-6;
  CertificateSearchOptions search;
  search.stop = stop;
  const IntervalSet opt = OptimizedCertificateOmegaIntervals(s.plant, g, exact, coarse, search);
  std::optional<double> cert;
  if (!opt.empty()) cert = opt.sup() ? opt.sup() : std::optional<double>(scan.hi);
  return {ex, cert};
}
}  // namespace

std::optional<double> CertifiedOmegaMax(const Scenario& s, double kappa) {
  internal::CheckPositive(kappa, "kappa");
  return OmegaMaxPair(s, kappa).second;
}

KappaSearch BestKappa(const Scenario& s, double lo, double hi, const RunControl& budget) {
  internal::CheckPositive(lo, "kappa range lo");
  if (!(hi > lo) || !std::isfinite(hi))
    internal::Fail("kappa range hi", internal::Num(hi),
                   "a finite number > lo (" + internal::Num(lo) + ")");
  if (const std::string e = budget.Validate(); !e.empty()) throw std::invalid_argument(e);
  const Deadline deadline(budget);
  KappaSearch out;
  const auto stop = [&deadline] { return deadline.Passed(); };
  auto value = [&](double log_kappa) {
    ++out.evaluations;
    return OmegaMaxPair(s, std::exp(log_kappa), stop).second.value_or(0.0);
  };
  // Coarse scan: the certified ω_max need not be unimodal in κ.
  double best_z = std::log(lo), best_v = -1.0;
  bool cut = false;
  for (int k = 0; k < 9; ++k) {
    if (k > 0 && deadline.Passed()) {
      cut = true;
      break;
    }
    const double z = std::log(lo) + (std::log(hi) - std::log(lo)) * k / 8.0;
    const double v = value(z);
    if (v > best_v) {
      best_v = v;
      best_z = z;
    }
  }
  if (best_v > 0.0 && !cut && !deadline.Passed()) {
    internal::SubplexOptions o;
    o.maximize = true;
    o.lower = {std::log(lo)};
    o.upper = {std::log(hi)};
    o.stop = [&] { return deadline.Passed(); };  // a cancel or the budget
    o.xtol_rel = 1e-4;
    o.xtol_abs = 1e-3;
    o.max_evaluations = 30;
    o.initial_step = {(std::log(hi) - std::log(lo)) / 16.0};
    if (std::isfinite(budget.max_seconds)) o.max_seconds = deadline.Remaining();
    std::vector<double> z{best_z};
    double v = best_v;
    out.note = internal::Subplex([&](std::span<const double> x) { return value(x[0]); }, z, v, o);
    if (v > best_v) {
      best_v = v;
      best_z = z[0];
    }
  } else if (best_v > 0.0) {
    out.note = "scan stopped at the time limit, no polish";
  } else {
    out.note = cut ? "no kappa certified before the time limit"
                   : "no kappa in the range certifies any omega";
  }
  out.found = best_v > 0.0;
  out.kappa = std::exp(best_z);
  if (out.found && (out.kappa <= lo * (1 + 1e-3) || out.kappa >= hi * (1 - 1e-3)))
    out.note += "; the best kappa is at an end of the searched range";
  const auto pair = OmegaMaxPair(s, out.kappa, stop);
  out.time_limited = deadline.Passed();  // never true without a budget; the last evaluation too
  out.certified_omega_max = pair.second.value_or(0.0);
  out.exact_omega_max = pair.first.value_or(0.0);
  return out;
}

RegionSummary Region(const Scenario& s, const RegionOptions& given) {
  RegionSummary report;
  RegionOptions options = given;  // beyond 8 axes: the default budget where none is given
  options.control = StagedRunControl(s, given.control, "region", &report.budget_default);
  report.budget_seconds = options.control.max_seconds;
  // ComputeRegionMap validates the options and the scenario first.
  const Deadline deadline(options.control);
  report.map = ComputeRegionMap(s, options);
  report.termination = report.map.termination;
  if (deadline.Passed()) {
    report.termination = Termination::kTimeLimit;
    report.best_kappa.note = "not run: time limit reached";
    return report;
  }
  RunControl rest;  // what is left of the budget, and the same cancel
  rest.max_seconds = std::max(1e-3, deadline.Remaining());
  rest.cancel = options.control.cancel;
  report.best_kappa = BestKappa(s, options.kappa_search_lo, options.kappa_search_hi, rest);
  if (report.best_kappa.time_limited || deadline.Passed()) {
    report.termination = Termination::kTimeLimit;
    return report;  // the T table is not computed
  }
  rest.max_seconds = std::max(1e-3, deadline.Remaining());
  report.omega_max_vs_T = OmegaMaxVersusT(s, options.T_factors, rest);
  if (deadline.Passed()) report.termination = Termination::kTimeLimit;
  return report;
}

std::vector<TScalingRow> OmegaMaxVersusT(const Scenario& s, const std::vector<double>& factors,
                                         const RunControl& control) {
  if (const std::string e = control.Validate(); !e.empty()) throw std::invalid_argument(e);
  const Deadline deadline(control);
  const auto stop = [&deadline] { return deadline.Passed(); };
  std::vector<TScalingRow> rows;
  for (double f : factors) {
    internal::CheckPositive(f, "T factor");
    if (deadline.Passed()) break;  // the rows not begun are left out
    Scenario t = s;
    t.plant.T = f * s.plant.T;
    const auto pair = OmegaMaxPair(t, s.gains.kappa, stop);
    if (deadline.Passed()) break;  // cut inside: its certified ω_max is not the row's
    rows.push_back({f, t.plant.T, pair.first, pair.second});
  }
  return rows;
}

}  // namespace adrcert
