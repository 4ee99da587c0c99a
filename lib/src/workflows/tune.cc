#include "adrcert/workflows/tune.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/peak_bound.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"
#include "numerics/subplex.h"

namespace adrcert {

std::string_view ToString(TuneObjective objective) {
  return objective == TuneObjective::kTight ? "tight" : "lyapunov";
}

namespace {
// `stop` (may be empty): the budget's poll, passed to the certificate searches.
double BoundAt(const Scenario& base, double omega, double kappa, TuneObjective obj,
               const std::function<bool()>& stop) {
  Scenario s = base;
  s.gains.omega = omega;
  s.gains.kappa = kappa;
  CertificateSearchOptions search;
  search.stop = stop;
  CertificateSearcher searcher(s.plant, s.gains, search);
  if (searcher.Exists(omega) != Verdict::kProved) return std::numeric_limits<double>::infinity();
  const BoundInputs in = DeriveBoundInputs(s);
  if (obj == TuneObjective::kTight) {
    // crosscheck's tight bound without the δ-split's LMI (too slow for ~90 evaluations).
    const PeakBound pb = ComputeTightPeakBound(s, in, /*delta_split=*/false).peak;
    return pb.status == PeakBound::Status::kNotApplicable ? std::numeric_limits<double>::infinity()
                                                          : pb.peak_e1.maxCoeff();
  }
  // Exists proved a certificate, so the theory applies (B_model = B, w_c = z3).
  const CertifiedBounds cb = ComputeCertifiedBounds(s, SearchCertificate(s.plant, s.gains, search),
                                                    /*tune_for_bound=*/false);
  return cb.ultimate_e1 ? cb.ultimate_e1->maxCoeff() : std::numeric_limits<double>::infinity();
}
}  // namespace

TuneSummary Tune(const Scenario& s, const TuneOptions& options) {
  const TuneObjective obj = options.objective;
  TuneSummary out;
  // Beyond 8 axes: the default budget where none is given.
  const RunControl control = StagedRunControl(s, options.control, "tune", &out.budget_default);
  out.budget_seconds = control.max_seconds;
  ValidateScenario(s);
  if (const std::string e = control.Validate(); !e.empty()) throw std::invalid_argument(e);
  Deadline deadline(control);
  const auto stop = [&deadline] { return deadline.Passed(); };
  const int max_eval = obj == TuneObjective::kTight ? 60 : 40;
  const double total = 1 + 28 + max_eval;  // start, grid, polish
  if (s.compensation.w_c != DisturbanceCompensation::kObserver || !s.plant.model_matches()) {
    out.note = "the certificate theory needs w_c = z3 and B_model = B";
    return out;
  }
  const double w0 = s.gains.omega;
  const double start = BoundAt(s, w0, s.gains.kappa, obj, stop);
  out.start_bound = std::isfinite(start) ? start : 0.0;
  // The searched box in (log ω, log κ): ω ∈ [w0/30, 30 w0], κ ∈ [1e-2, 3]; a 7×4 grid first.
  const std::vector<double> lb{std::log(w0 / 30.0), std::log(1e-2)};
  const std::vector<double> ub{std::log(w0 * 30.0), std::log(3.0)};
  double best = std::isfinite(start) ? start : std::numeric_limits<double>::infinity();
  double bz = std::log(w0), bk = std::log(s.gains.kappa);
  for (int i = 0; i <= 6 && out.termination == Termination::kComplete; ++i)
    for (int k = 0; k <= 3; ++k) {
      deadline.Report(1 + out.evaluations, total);
      if (deadline.Passed()) {
        out.termination = Termination::kTimeLimit;
        break;
      }
      const double zw = lb[0] + (ub[0] - lb[0]) * i / 6.0;
      const double zk = lb[1] + (ub[1] - lb[1]) * k / 3.0;
      const double v = BoundAt(s, std::exp(zw), std::exp(zk), obj, stop);
      ++out.evaluations;
      if (v < best) {
        best = v;
        bz = zw;
        bk = zk;
      }
    }
  if (!std::isfinite(best)) {
    out.note = out.termination == Termination::kTimeLimit
                   ? "no certified (omega, kappa) found before the time limit"
                   : "no certified (omega, kappa) in the searched box";
    return out;
  }
  const auto bound = [&](std::span<const double> z) {
    ++out.evaluations;
    deadline.Report(1 + out.evaluations, total);
    const double v = BoundAt(s, std::exp(z[0]), std::exp(z[1]), obj, stop);
    return std::isfinite(v) ? v : 1e300;
  };
  internal::SubplexOptions o;
  o.lower = lb;
  o.upper = ub;
  o.stop = [&] { return deadline.Passed(); };  // a cancel, or the budget
  o.max_evaluations = max_eval;
  if (std::isfinite(control.max_seconds)) o.max_seconds = deadline.Remaining();
  o.xtol_rel = 1e-4;
  o.initial_step = {0.5, 0.5};
  // Clamped: a grid point computed in floating point can sit an ulp outside the box.
  std::vector<double> z{std::clamp(bz, lb[0], ub[0]), std::clamp(bk, lb[1], ub[1])};
  double v = best;
  if (out.termination == Termination::kTimeLimit)
    out.note = "grid cut at the time limit; no polish";
  else
    out.note = internal::Subplex(bound, z, v, o);
  if (deadline.Passed()) out.termination = Termination::kTimeLimit;  // never without a budget
  if (v < best) {
    best = v;
    bz = z[0];
    bk = z[1];
  }
  out.found = true;
  out.omega = std::exp(bz);
  out.kappa = std::exp(bk);
  out.bound = best;
  return out;
}

}  // namespace adrcert
