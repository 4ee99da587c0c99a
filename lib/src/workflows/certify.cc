#include "adrcert/workflows/certify.h"

#include <functional>
#include <stdexcept>
#include <utility>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"

namespace adrcert {

namespace {
// Where the covering stopped short on the box of the ωT scaling (the nominal plant, every lag
// in [0, T]), the box at ω is stable iff the nominal loop is stable at every ω' ≤ ω
// (RobustExactFromNominal): proved when the nominal set's first interval (0, ω_max] contains
// ω with its interior proved from 0 (crossings, the tail closed by the optimized edge).
// `stop`: the stage's budget poll (a cut edge leaves the tail open: not proved).
void ProveRobustExactByScaling(const Scenario& s, CertifySummary& r,
                               const std::function<bool()>& stop) {
  RobustExactResult& e = r.robust.exact;
  if (e.stable || !e.note.empty() || e.worst_verdict == HurwitzVerdict::Decision::kUnstable) return;
  const LogScanOptions scan;
  IntervalSet nominal = StableOmegaIntervals(s.plant, s.gains, s.compensation.w_c, scan);
  if (s.plant.model_matches() && s.compensation.w_c == DisturbanceCompensation::kObserver) {
    CertificateSearchOptions co;
    co.stop = stop;
    CloseTailByCertificate(nominal,
                           OptimizedCertificateOmegaIntervals(s.plant, s.gains, nominal, scan, co));
  }
  const std::optional<IntervalSet> by =
      RobustExactFromNominal(r.robust.box, s.plant, s.compensation.w_c, nominal, scan, &s.gains);
  if (!by || nominal.empty()) return;
  const Interval& first = nominal.intervals.front();
  const double w = s.gains.omega;
  if (first.lo == 0.0 && !first.interior.empty() && first.interior_from == 0.0 &&
      w <= first.hi.value_or(scan.hi) && first.verified) {
    e.stable = true;
    e.proof = kInteriorByScaling;
    e.proof_note.clear();
  }
}
// A certificate's outcome: proved when it passed the verification; its absence proves
// nothing (a search that found none is not a proof that none exists).
template <class Certificate>
Outcome CertificateOutcome(const Certificate& c, std::string message) {
  Outcome o;
  if (c.certified()) {
    o.verdict = Verdict::kProved;
    o.decided_by = "verified_certificate";
  } else if (c.status == Certificate::Status::kNotApplicable) {
    o.verdict = Verdict::kNotApplicable;
  }
  o.message = std::move(message);
  return o;
}

// docs/theory.md §11 ("implied by a certificate") and §13 (boxes).
Outcome RobustExactOutcome(const RobustCertify& rc) {
  const RobustExactResult& e = rc.exact;
  Outcome o;
  if (e.note.empty() && e.stable) {
    o.verdict = Verdict::kProved;
    o.decided_by = std::string(e.proof);
  } else if (e.note.empty() && e.worst_verdict == HurwitzVerdict::Decision::kUnstable) {
    o.verdict = Verdict::kRefuted;
    o.decided_by = "corners_and_local_search";
  } else if (rc.certified.certified()) {
    o.verdict = Verdict::kProved;
    o.decided_by = "robust_certificate";
    o.message = "implied by the time-varying certificate; the search alone is undecided";
  } else if (rc.parameter_dependent.certified()) {
    o.verdict = Verdict::kProved;
    o.decided_by = "parameter_dependent_certificate";
    o.message = "implied by the constant-T certificate; the search alone is undecided";
  } else {
    o.message = !e.note.empty() ? e.note : e.proof_note;
  }
  return o;
}

// A claim whose stage the budget left out: undecided, by the time limit.
Outcome NotComputed() {
  Outcome o;
  o.termination = Termination::kTimeLimit;
  o.message = "not computed: the time limit was reached before this stage";
  return o;
}

// The nominal Stein certificate's V with the faster decay the robust search proves on the
// box of the one plant (CertifySampledRobust: the decay-scaled SDP candidates, checked on the
// enclosed A_d), where it proves a larger margin; the Stein solution stands otherwise. The
// same question as `sampled.robust.certified` of a zero-width box, the same answer.
void ImproveSteinDecay(const Scenario& s, const PhysicalGains& physical, const SampledLoop& loop,
                       SteinCertificate& stein) {
  const int n = s.plant.n();
  RobustBox one;
  one.B_ref = s.plant.B;
  one.B_model = s.plant.B_model;
  one.s_lo = one.s_hi = Eigen::VectorXd::Ones(n);
  one.T_lo = one.T_hi = s.plant.T;
  one.friction_lo = one.friction_hi = one.compensation_lo = one.compensation_hi =
      Eigen::VectorXd::Zero(n);
  one.w_c = s.compensation.w_c;
  SampledRobustCertificateOptions o;
  o.max_cells = 16;  // one cell: the point
  const SampledRobustCertificate c = CertifySampledRobust(one, physical, loop, o);
  if (!c.certified() || !(c.margin > stein.margin)) return;
  stein.certified = true;
  stein.P = c.P;
  stein.margin = c.margin;
  stein.decay_per_sample = c.decay_per_sample;
  stein.method = SteinCertificate::Method::kDecaySdp;
}

constexpr std::string_view kNoUncertaintyNote =
    "the scenario has no uncertainty box (the default box is the continuous loop's)";

CertifyVerdicts Decide(const CertifySummary& r) {
  CertifyVerdicts v;
  v.exact = StabilityOutcome(r.exact.verdict, kHurwitzMethod);
  v.paper = CertificateOutcome(r.paper, "");
  v.optimized = CertificateOutcome(r.optimized, r.optimized.solver_note);
  if (r.sampled) {
    v.sampled = StabilityOutcome(r.sampled->stability.verdict, kSteinMethod);
    v.sampled_robust_exact = r.sampled->robust_exact.outcome;
    v.sampled_robust_certified = r.sampled->robust_certified.outcome;
  } else {
    v.sampled.verdict = Verdict::kNotApplicable;
    v.sampled_robust_exact.verdict = Verdict::kNotApplicable;
    v.sampled_robust_certified.verdict = Verdict::kNotApplicable;
  }
  v.robust_exact = RobustExactOutcome(r.robust);
  v.robust_certified = CertificateOutcome(r.robust.certified, r.robust.certified.note);
  v.robust_parameter_dependent =
      CertificateOutcome(r.robust.parameter_dependent, r.robust.parameter_dependent.note);
  const Completion& c = r.completion;
  if (!c.computed("optimized_certificate")) v.optimized = NotComputed();
  if (!c.computed("sampled")) v.sampled = NotComputed();
  if (!c.computed("robust.exact")) v.robust_exact = NotComputed();
  if (!c.computed("robust.certified")) v.robust_certified = NotComputed();
  if (!c.computed("robust.parameter_dependent")) v.robust_parameter_dependent = NotComputed();
  if (r.sampled && !c.computed("sampled.robust.exact")) v.sampled_robust_exact = NotComputed();
  if (r.sampled && !c.computed("sampled.robust.certified"))
    v.sampled_robust_certified = NotComputed();
  // A stage cut inside keeps what it proved, at the time limit.
  const std::pair<const char*, Outcome*> sections[] = {
      {"optimized_certificate", &v.optimized},
      {"robust.exact", &v.robust_exact},
      {"robust.certified", &v.robust_certified},
      {"robust.parameter_dependent", &v.robust_parameter_dependent},
      {"sampled.robust.exact", &v.sampled_robust_exact},
      {"sampled.robust.certified", &v.sampled_robust_certified}};
  for (const auto& [section, outcome] : sections)
    if (c.cut(section)) outcome->termination = Termination::kTimeLimit;
  return v;
}
}  // namespace

std::string CertifyOptions::Validate() const { return control.Validate(); }

CertifySummary Certify(const Scenario& s, const CertifyOptions& options) {
  // Beyond 8 axes under a budget (the caller's, else the default): what is computed in it
  // is returned, labelled. Beyond 16 axes refused, before anything else is read.
  bool budget_default = false;
  const RunControl control = StagedRunControl(s, options.control, "certify", &budget_default);
  ValidateScenario(s);
  if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
  CertifySummary r;
  const std::optional<SampledLoop> loop = SampledLoopOf(s);
  StageRunner stages(control, loop ? 8 : 5, r.completion);
  r.completion.budget_default = budget_default;
  r.warnings = NumericalWarnings(s.plant, s.gains);
  const PhysicalGains physical = s.physical();
  // The nominal loop, its lag limit and the paper's certificate: always (milliseconds).
  stages.Begin({});
  r.exact = AnalyzeExactStability(s.plant, physical, s.compensation.w_c);
  r.T_limit = MaxStableTimeConstant(s.plant, s.gains, s.compensation.w_c);
  const bool observer = s.compensation.w_c == DisturbanceCompensation::kObserver;
  if (observer) {
    r.paper = EvaluatePaperCertificate(s.plant, s.gains, s.weights);
  } else {
    r.paper.Qc = s.weights.Qc;
    r.paper.Qo = s.weights.Qo;  // status stays kNotApplicable: the theory assumes w_c = ẑ3
  }
  if (stages.Begin({"optimized_certificate", "bounds"}) && observer) {
    // Both searches poll the budget: a cut search reports its best point, verified as ever.
    CertificateSearchOptions co;
    co.stop = stages.Poll("optimized_certificate");
    r.optimized = SearchCertificate(s.plant, s.gains, co);
    r.bounds = ComputeCertifiedBounds(s, r.optimized, true, stages.Poll("bounds"));
  }
  if (loop && stages.Begin({"sampled"})) {
    SampledCertify sc;
    sc.loop = *loop;
    sc.stability = AnalyzeSampledStability(s.plant, physical, s.compensation.w_c, *loop);
    sc.period_limit =
        MaxStableSamplePeriod(s.plant, physical, s.compensation.w_c, loop->observer, loop->delay);
    sc.stein = SolveSteinCertificate(
        EnclosedSampledLoopMatrix(s.plant, physical, s.compensation.w_c, *loop));
    ImproveSteinDecay(s, physical, *loop, sc.stein);
    r.sampled = sc;
  }
  r.robust.box = RobustBoxOf(s);
  r.robust.from_uncertainty = s.uncertainty.has_value();
  // The robust stages poll the budget inside: the covering before each sub-box (a cut box is
  // not proved stable), the certificate searches before each SDP (a cut search keeps the V it
  // has verified, else is undecided); a cut stage is labelled (cut_short).
  if (stages.Begin({"robust.exact"})) {
    RobustExactOptions o;
    o.stop = stages.Poll("robust.exact");
    r.robust.exact = AnalyzeRobustExact(r.robust.box, physical, o);
    ProveRobustExactByScaling(s, r, o.stop);
  }
  if (stages.Begin({"robust.certified"})) {
    RobustCertificateOptions o;
    o.stop = stages.Poll("robust.certified");
    r.robust.certified = SearchRobustCertificate(r.robust.box, physical, o);
  }
  if (stages.Begin({"robust.parameter_dependent"})) {
    RobustCertificateOptions pd;
    pd.parameter_dependent = true;
    pd.stop = stages.Poll("robust.parameter_dependent");
    r.robust.parameter_dependent = SearchRobustCertificate(r.robust.box, physical, pd);
  }
  if (r.sampled && stages.Begin({"sampled.robust.exact"})) {
    SampledRobustExact& sre = r.sampled->robust_exact;
    if (r.robust.from_uncertainty) {
      SampledRobustOptions so;
      so.control.cancel = stages.Poll("sampled.robust.exact");
      sre = AnalyzeSampledRobustExact(r.robust.box, physical, *loop, so);
    } else {
      sre.outcome.verdict = Verdict::kNotApplicable;
      sre.note = std::string(kNoUncertaintyNote);
      sre.outcome.message = sre.note;
    }
  }
  if (r.sampled && stages.Begin({"sampled.robust.certified"})) {
    SampledRobustCertificate& src = r.sampled->robust_certified;
    if (r.robust.from_uncertainty) {
      SampledRobustCertificateOptions so;
      so.control.cancel = stages.Poll("sampled.robust.certified");
      src = CertifySampledRobust(r.robust.box, physical, *loop, so);
    } else {
      src.outcome.verdict = Verdict::kNotApplicable;
      src.status = "not_applicable";
      src.note = std::string(kNoUncertaintyNote);
      src.outcome.message = src.note;
    }
  }
  stages.Finish();
  r.verdicts = Decide(r);
  return r;
}

}  // namespace adrcert
