#include "adrcert/workflows/crosscheck.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/analysis/sampled_value_bound.h"
#include "adrcert/common/fields.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"

namespace adrcert {

using Eigen::VectorXd;

namespace {
bool TheoryApplies(const Scenario& s) {
  return s.compensation.w_c == DisturbanceCompensation::kObserver && s.plant.model_matches();
}

// Per axis the smallest valid bound of the three routes; the note says which.
PeakBound CombinePeakBounds(const PeakBound& derivative, const ValueBoundedPeak& value, int n) {
  PeakBound out;
  out.l1 = value.l1;
  out.loop_gain = derivative.loop_gain;
  const bool has_derivative = derivative.status != PeakBound::Status::kNotApplicable;
  const bool has_value = value.value_e1.size() == n;
  const bool has_split =
      value.split.status == EllipsoidBound::Status::kVerified && value.split.peak_e1.size() == n;
  if (!has_derivative && !has_value) {
    out.note = "the exogenous-input loop is not proved stable: no bound";
    return out;
  }
  out.peak_e1.resize(n);
  out.routes.assign(static_cast<std::size_t>(n), "");
  for (int i = 0; i < n; ++i) {
    double best = std::numeric_limits<double>::infinity();
    std::string route;
    auto take = [&](bool ok, double v, const char* name) {
      if (ok && v < best) {
        best = v;
        route = name;
      }
    };
    take(has_derivative, has_derivative ? derivative.peak_e1[i] : 0.0, "derivative");
    take(has_value, has_value ? value.value_e1[i] : 0.0, "value");
    take(has_split && std::isfinite(value.split.peak_e1[i]),
         has_split ? value.split.peak_e1[i] : 0.0, "delta_split");
    out.peak_e1[i] = best;
    out.routes[static_cast<std::size_t>(i)] = route;
  }
  const bool only_derivative = std::all_of(out.routes.begin(), out.routes.end(),
                                           [](const std::string& r) { return r == "derivative"; });
  out.status = only_derivative ? derivative.status : PeakBound::Status::kValueBounded;
  std::string note = "per axis the smallest of: derivative route (" + derivative.note +
                     "); value route (sup bounds of h + q, h_u and xd'' or xd(3) through the "
                     "exogenous-input loop, docs/theory.md §12); delta-split (" +
                     std::string(ToString(value.split.status)) +
                     (value.split.note.empty() ? "" : ": " + value.split.note) + "). Used:";
  for (int i = 0; i < n; ++i) {
    const std::string& r = out.routes[static_cast<std::size_t>(i)];
    note += " axis " + std::to_string(i) + " " + r;
    if (r == "value" && static_cast<int>(value.reference_route.size()) == n)
      note += " (reference by " + value.reference_route[static_cast<std::size_t>(i)] + " route)";
    note += i + 1 < n ? "," : ".";
  }
  out.note = note;
  return out;
}
// The sampled loop's value-bounded bound (sampled_value_bound.h); measurement noise is
// Gaussian, so no sup bound exists with it.
PeakBound SampledPeak(const Scenario& s) {
  PeakBound out;
  if (s.simulation.noise_std > 0.0) {
    out.note = "not applicable: simulation.noise_std > 0 (Gaussian noise has no sup bound)";
    return out;
  }
  const int n = s.n();
  const SampledValueBound b = ComputeSampledValueBound(
      s.plant, s.physical(), s.compensation.w_c, *SampledLoopOf(s), DeriveSampledValueInputs(s));
  out.note = b.note;
  if (!b.stable || !b.converged) return out;
  out.status = PeakBound::Status::kValueBounded;
  out.peak_e1 = b.peak_e1;
  out.routes.assign(static_cast<std::size_t>(n), "sampled_value");
  out.note = "value route for the sampled loop: " + b.note +
             " (sup bounds of h + q, h_u, the reference's first three derivatives and the "
             "encoder rounding)";
  return out;
}
}  // namespace

CertifiedBounds ComputeCertifiedBounds(const Scenario& s, bool tune_for_bound,
                                       const std::function<bool()>& stop) {
  if (!TheoryApplies(s)) return ComputeCertifiedBounds(s, OptimizedCertificate{}, tune_for_bound);
  CertificateSearchOptions search;
  search.stop = stop;
  return ComputeCertifiedBounds(s, SearchCertificate(s.plant, s.gains, search), tune_for_bound,
                                stop);
}

CertifiedBounds ComputeCertifiedBounds(const Scenario& s, const OptimizedCertificate& certificate,
                                       bool tune_for_bound, const std::function<bool()>& stop) {
  CertifiedBounds out;
  out.inputs = DeriveBoundInputs(s);
  if (!TheoryApplies(s)) return out;
  out.certificate = certificate;
  if (!out.certificate.certified()) return out;
  out.margin_bounds = ComputeLyapunovBounds(s.plant, s.gains, out.certificate.Pc,
                                            out.certificate.Po, 1.0, out.inputs);
  if (tune_for_bound)
    out.tuned = TuneCertificateForBound(s.plant, s.gains, out.certificate.Pc, out.certificate.Po,
                                        out.inputs, stop);
  for (const LyapunovBounds* b : {&out.margin_bounds, &out.tuned.bounds}) {
    if (!b->valid || (b == &out.tuned.bounds && !out.tuned.found)) continue;
    out.ultimate_zeta = std::min(out.ultimate_zeta.value_or(1e300), b->ultimate_zeta);
    out.paper_ultimate_zeta =
        std::min(out.paper_ultimate_zeta.value_or(1e300), b->paper_ultimate_zeta);
    out.ultimate_e1 =
        out.ultimate_e1 ? VectorXd(out.ultimate_e1->cwiseMin(b->ultimate_e1)) : b->ultimate_e1;
  }
  return out;
}

TightPeakBound ComputeTightPeakBound(const Scenario& s, const BoundInputs& inputs,
                                     bool delta_split) {
  TightPeakBound out;
  const int n = s.n();
  if (s.simulation.mode == SimulationSettings::Mode::kSampled) {
    out.derivative.note =
        "not applicable: the derivative route is for the continuous loop (docs/theory.md §8)";
    out.peak = SampledPeak(s);
    return out;
  }
  if (TheoryApplies(s)) {
    out.derivative = ComputePeakBound(s.plant, s.gains, inputs);
  } else {
    out.derivative.note =
        "not applicable: its error dynamics (docs/theory.md §2) assume w_c = z3 and B_model = B";
  }
  ValueBoundInputs vin = DeriveValueBoundInputs(s);
  if (!delta_split) vin.slope.resize(0);
  if (out.derivative.l1.stable && out.derivative.l1.converged) {
    vin.reference_l1 = out.derivative.l1.norms.topLeftCorner(n, n);
  }
  out.value = ComputeValueBoundedPeak(s.plant, s.physical(), s.compensation.w_c, vin);
  out.peak = CombinePeakBounds(out.derivative, out.value, n);
  return out;
}

std::string_view ToString(CrosscheckSummary::Soundness s) {
  // In declaration order: kSound, kBoundFailed, kNotChecked.
  return NameByIndex(s, {"sound", "bound_failed", "not_checked"});
}

CrosscheckSummary Crosscheck(const Scenario& s, const CrosscheckOptions& options) {
  const bool worst_case = options.worst_case;
  CrosscheckSummary out;
  // Beyond 8 axes the budget covers the whole run (the default where none is given).
  const bool whole_run = s.n() > kMaxAxesCertificate;
  const RunControl control =
      StagedRunControl(s, options.control, "crosscheck", &out.budget_default);
  out.budget_seconds = control.max_seconds;
  ValidateScenario(s);
  if (const std::string e = control.Validate(); !e.empty()) throw std::invalid_argument(e);
  const Deadline deadline(control);
  std::function<bool()> stop;
  if (whole_run) stop = [&deadline] { return deadline.Passed(); };
  const int n = s.n();
  out.warnings = NumericalWarnings(s.plant, s.gains);
  out.lyapunov = ComputeCertifiedBounds(s, /*tune_for_bound=*/true, stop);
  if (whole_run && deadline.Passed()) out.termination = Termination::kTimeLimit;
  {
    TightPeakBound t = ComputeTightPeakBound(s, out.lyapunov.inputs);
    out.peak = std::move(t.peak);
    out.derivative_peak = std::move(t.derivative);
    out.value = std::move(t.value);
  }

  SimulationRequest request = MakeSimulationRequest(s);
  request.control = control;
  if (whole_run && std::isfinite(control.max_seconds))  // what is left of the run's budget
    request.control.max_seconds = std::max(1e-3, deadline.Remaining());
  out.simulated = Simulate(request);
  if (out.simulated.status == SimulationResult::Status::kTimeLimit)
    out.termination = Termination::kTimeLimit;
  {
    const double alpha =
        AnalyzeExactStability(s.plant, s.physical(), s.compensation.w_c).spectral_abscissa;
    out.transient_factor = std::exp(std::min(alpha * 0.75 * s.simulation.t_final, 700.0));
  }
  if (worst_case && whole_run && deadline.Passed()) {
    out.termination = Termination::kTimeLimit;  // the worst case is not run
  } else if (worst_case && out.derivative_peak.l1.stable && out.derivative_peak.l1.converged) {
    VectorXd wbar(2 * n);
    wbar << out.lyapunov.inputs.xd3, out.lyapunov.inputs.z3rate;
    VectorXd wc(n);
    for (int i = 0; i < n; ++i)
      wc[i] = WorstCasePeak(s.plant, s.physical(), out.derivative_peak.l1, wbar, i);
    out.worst_case_e1 = wc;
  }
  const SimulationResult& r = out.simulated;
  using S = CrosscheckSummary::Soundness;
  if (r.status != SimulationResult::Status::kOk) {
    out.soundness = S::kNotChecked;
    out.soundness_note = "the simulation did not run to t_final";
  } else if (out.transient_factor > kSteadyTail) {
    // The bounds are limsup bounds (t → ∞): a tail that still carries the transient is not
    // what they bound.
    out.soundness = S::kNotChecked;
    out.soundness_note =
        "the simulated tail is not yet the steady state the limsup bounds describe (lengthen "
        "simulation.t_final)";
  } else {
    bool below = false;
    if (out.lyapunov.ultimate_zeta && *out.lyapunov.ultimate_zeta < r.tail_max_zeta_bar)
      below = true;
    if (out.lyapunov.ultimate_e1 &&
        (out.lyapunov.ultimate_e1->array() < r.tail_max_abs_e1.array()).any())
      below = true;
    if (out.peak.status != PeakBound::Status::kNotApplicable &&
        (out.peak.peak_e1.array() < r.tail_max_abs_e1.array()).any())
      below = true;
    out.soundness = below ? S::kBoundFailed : S::kSound;
  }
  out.sound = out.soundness == S::kSound;
  return out;
}

}  // namespace adrcert
