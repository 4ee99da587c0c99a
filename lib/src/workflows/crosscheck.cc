#include "adrcert/workflows/crosscheck.h"

#include <algorithm>
#include <cmath>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"

namespace adrcert {

using Eigen::VectorXd;

namespace {
bool TheoryApplies(const Scenario& s) {
  return s.compensation.w_c == DisturbanceCompensation::kObserver && s.plant.model_matches();
}
}  // namespace

CertifiedBounds ComputeCertifiedBounds(const Scenario& s, bool tune_for_bound) {
  if (!TheoryApplies(s)) return ComputeCertifiedBounds(s, OptimizedCertificate{}, tune_for_bound);
  return ComputeCertifiedBounds(s, SearchCertificate(s.plant, s.gains), tune_for_bound);
}

CertifiedBounds ComputeCertifiedBounds(const Scenario& s, const OptimizedCertificate& certificate,
                                       bool tune_for_bound) {
  CertifiedBounds out;
  out.inputs = DeriveBoundInputs(s);
  if (!TheoryApplies(s)) return out;
  out.certificate = certificate;
  if (!out.certificate.certified()) return out;
  out.margin_bounds = ComputeLyapunovBounds(s.plant, s.gains, out.certificate.Pc,
                                            out.certificate.Po, 1.0, out.inputs);
  if (tune_for_bound)
    out.tuned = TuneCertificateForBound(s.plant, s.gains, out.certificate.Pc, out.certificate.Po,
                                        out.inputs);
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

CrosscheckResult Crosscheck(const Scenario& s, bool worst_case, const RunControl& control) {
  CheckAxisBudget(s, kMaxAxesCertificate, "crosscheck");
  ValidateScenario(s);
  CrosscheckResult out;
  out.warnings = NumericalWarnings(s.plant, s.gains);
  out.lyapunov = ComputeCertifiedBounds(s);
  if (TheoryApplies(s)) {
    out.peak = ComputePeakBound(s.plant, s.gains, out.lyapunov.inputs);
  } else {
    out.peak.note =
        "not applicable: the tight bound's error dynamics (MATH.md §2) assume w_c = z3 and "
        "B_model = B";
  }
  SimulationRequest request = MakeSimulationRequest(s);
  request.control = control;
  out.simulated = Simulate(request);
  {
    const double alpha =
        AnalyzeExactStability(s.plant, s.physical(), s.compensation.w_c).spectral_abscissa;
    out.transient_factor = std::exp(std::min(alpha * 0.75 * s.simulation.t_final, 700.0));
  }
  if (worst_case && out.peak.l1.stable) {
    const int n = s.n();
    VectorXd wbar(2 * n);
    wbar << out.lyapunov.inputs.xd3, out.lyapunov.inputs.z3rate;
    VectorXd wc(n);
    for (int i = 0; i < n; ++i) wc[i] = WorstCasePeak(s.plant, s.physical(), out.peak.l1, wbar, i);
    out.worst_case_e1 = wc;
  }
  const SimulationResult& r = out.simulated;
  out.sound = r.status == SimulationResult::Status::kOk;
  if (out.sound) {
    if (out.lyapunov.ultimate_zeta && *out.lyapunov.ultimate_zeta < r.tail_max_zeta_bar)
      out.sound = false;
    if (out.lyapunov.ultimate_e1 &&
        (out.lyapunov.ultimate_e1->array() < r.tail_max_abs_e1.array()).any())
      out.sound = false;
    if (out.peak.status != PeakBound::Status::kNotApplicable &&
        (out.peak.peak_e1.array() < r.tail_max_abs_e1.array()).any())
      out.sound = false;
  }
  return out;
}

}  // namespace adrcert
