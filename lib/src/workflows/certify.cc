#include "adrcert/workflows/certify.h"

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"

namespace adrcert {

CertifyResult Certify(const Scenario& s) {
  CheckAxisBudget(s, kMaxAxesCertificate, "certify");
  ValidateScenario(s);
  CertifyResult r;
  r.warnings = NumericalWarnings(s.plant, s.gains);
  const PhysicalGains physical = s.physical();
  r.exact = AnalyzeExactStability(s.plant, physical, s.compensation.w_c);
  r.T_limit = MaxStableTimeConstant(s.plant, s.gains, s.compensation.w_c);
  if (s.compensation.w_c == DisturbanceCompensation::kObserver) {
    r.paper = EvaluatePaperCertificate(s.plant, s.gains, s.weights);
    r.optimized = SearchCertificate(s.plant, s.gains);
    r.bounds = ComputeCertifiedBounds(s, r.optimized);
  } else {
    r.paper.Qc = s.weights.Qc;
    r.paper.Qo = s.weights.Qo;  // status stays kNotApplicable: the theory assumes w_c = ẑ3
  }
  if (const std::optional<SampledLoop> loop = SampledLoopOf(s)) {
    SampledCertify sc;
    sc.loop = *loop;
    sc.stability = AnalyzeSampledStability(s.plant, physical, s.compensation.w_c, *loop);
    sc.period_limit =
        MaxStableSamplePeriod(s.plant, physical, s.compensation.w_c, loop->observer, loop->delay);
    sc.stein =
        SolveSteinCertificate(EnclosedSampledLoopMatrix(s.plant, physical, s.compensation.w_c, *loop));
    r.sampled = sc;
  }
  r.robust.box = RobustBoxOf(s);
  r.robust.from_uncertainty = s.uncertainty.has_value();
  r.robust.exact = AnalyzeRobustExact(r.robust.box, physical);
  r.robust.certified = SearchRobustCertificate(r.robust.box, physical);
  RobustCertificateOptions pd;
  pd.parameter_dependent = true;
  r.robust.parameter_dependent = SearchRobustCertificate(r.robust.box, physical, pd);
  return r;
}

}  // namespace adrcert
