#include "adrcert/workflows/bandwidth.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/analysis/sampled_robust_certificate.h"
#include "adrcert/model/valid_ranges.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"
#include "common/check.h"

namespace adrcert {

std::string BandwidthOptions::Validate() const {
  if (std::string err = scan.Validate(); !err.empty()) return "scan." + err;
  // The searched ω lie in the valid ω range (model/valid_ranges.h), as a scenario's ω does.
  if (!ranges::kOmega.Accepts(scan.lo))
    return "scan.lo = " + internal::Num(scan.lo) + ": expected " + ranges::kOmega.Expected();
  if (!ranges::kOmega.Accepts(scan.hi))
    return "scan.hi = " + internal::Num(scan.hi) + ": expected " + ranges::kOmega.Expected();
  if (std::string err = search.Validate(); !err.empty()) return "search." + err;
  if (std::string err = control.Validate(); !err.empty()) return "control." + err;
  if (std::string e = internal::IntegerRangeError("optimized_points_per_decade",
                                                  optimized_points_per_decade, 1, 10000);
      !e.empty())
    return e;
  if (!(sampled_robust_tolerance >= 1e-8 && sampled_robust_tolerance <= 0.02))
    return "sampled_robust_tolerance = " + internal::Num(sampled_robust_tolerance) +
           ": expected a number in [1e-8, 0.02]";
  if (kappa && !ranges::kKappa.Accepts(*kappa))  // the scenario file's range for gains.kappa
    return "kappa = " + internal::Num(*kappa) + ": expected " + ranges::kKappa.Expected();
  return {};
}

namespace {
// The cells of one ω point's covering in the sampled robust scans: the scan needs a verdict per
// point, and one near the set's edge that needs more stays undecided (counted).
constexpr int kSampledRobustScanCells = 256;
// The cells of a point of the sampled robust certified ω scan (certify's default).
constexpr int kSampledRobustCertificateCells = 1024;
}  // namespace

BandwidthSummary Bandwidth(const Scenario& s, const BandwidthOptions& options) {
  // Beyond 8 axes under a budget (the caller's, else the default): what is computed in it
  // is returned, labelled. Beyond 16 axes refused, before anything else is read.
  bool budget_default = false;
  const RunControl control = StagedRunControl(s, options.control, "bandwidth", &budget_default);
  ValidateScenario(s);
  if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
  ScaledGains g = s.gains;
  if (options.kappa) g.kappa = *options.kappa;
  BandwidthSummary r;
  r.sampled_loop = SampledLoopOf(s);
  StageRunner stages(control, r.sampled_loop ? 8 : 5, r.completion);
  r.completion.budget_default = budget_default;
  r.warnings = NumericalWarnings(s.plant, g);
  r.kappa = g.kappa;
  r.T = s.plant.T;
  stages.Begin({});  // the exact set: always
  r.exact = StableOmegaIntervals(s.plant, g, s.compensation.w_c, options.scan);
  if (r.sampled_loop && stages.Begin({"sampled"}))
    r.sampled =
        SampledStableOmegaIntervals(s.plant, g, s.compensation.w_c, *r.sampled_loop, options.scan);
  r.certificate_applicable =
      s.plant.model_matches() && s.compensation.w_c == DisturbanceCompensation::kObserver;
  r.paper.range_lo = r.optimized.range_lo = options.scan.lo;
  r.paper.range_hi = r.optimized.range_hi = options.scan.hi;
  if (stages.Begin({"paper_certificate", "optimized_certificate"}) && r.certificate_applicable) {
    r.paper = PaperCertificateOmegaIntervals(s.plant, g, s.weights, options.scan);
    LogScanOptions coarse = options.scan;
    coarse.points_per_decade = options.optimized_points_per_decade;
    coarse.relative_tolerance = std::max(options.scan.relative_tolerance, 1e-8);
    // The edge's SDP and the existence tests poll the budget: a cut set keeps only what was
    // verified before, labelled (cut_short).
    CertificateSearchOptions search = options.search;
    search.stop = stages.Poll("optimized_certificate");
    r.optimized = OptimizedCertificateOmegaIntervals(s.plant, g, r.exact, coarse, search);
    CloseTailByCertificate(r.exact, r.optimized);
  }
  const RobustBox box = RobustBoxOf(s);
  r.robust_from_uncertainty = s.uncertainty.has_value();
  for (IntervalSet* set : {&r.robust_exact, &r.robust_certified, &r.robust_parameter_dependent}) {
    set->range_lo = options.scan.lo;
    set->range_hi = options.scan.hi;
  }
  if (stages.Begin({"robust.exact"})) {
    if (auto by_scaling =
            RobustExactFromNominal(box, s.plant, s.compensation.w_c, r.exact, options.scan, &g)) {
      r.robust_exact = std::move(*by_scaling);
      r.robust_exact_by_scaling = true;
    } else {
      // The proof polls the budget between its coverings: a cut leaves the unproved
      // intervals the search's, labelled (cut_short).
      RobustExactOptions o;
      o.stop = stages.Poll("robust.exact");
      r.robust_exact = RobustExactOmegaIntervals(box, g, options.scan, o);
    }
  }
  LogScanOptions coarse = options.scan;
  coarse.points_per_decade = options.optimized_points_per_decade;
  // The certified sets poll the budget before each SDP: a cut leaves the points not yet
  // tested undecided (not certified), labelled (cut_short).
  if (stages.Begin({"robust.certified"})) {
    RobustCertificateOptions o;
    o.stop = stages.Poll("robust.certified");
    r.robust_certified = RobustCertifiedOmegaIntervals(box, g, r.robust_exact, coarse, o);
  }
  r.robust_parameter_dependent_applicable = ParameterDependentApplies(box);
  if (stages.Begin({"robust.parameter_dependent"}) && r.robust_parameter_dependent_applicable) {
    RobustCertificateOptions o;
    o.parameter_dependent = true;
    o.stop = stages.Poll("robust.parameter_dependent");
    r.robust_parameter_dependent =
        RobustCertifiedOmegaIntervals(box, g, r.robust_exact, coarse, o, &r.robust_certified);
  }
  if (r.sampled_loop && r.sampled) {
    if (!r.robust_from_uncertainty)
      r.sampled_robust_note =
          "the scenario has no uncertainty box (the default box is the continuous loop's)";
    else
      r.sampled_robust_note = SampledRobustExactNotApplicable(box);
    LogScanOptions sc = coarse;
    sc.relative_tolerance = options.sampled_robust_tolerance;
    // The coverings poll the workflow's budget: once it is spent every further point is
    // undecided (not stable), and the stage is labelled cut short.
    if (r.sampled_robust_note.empty() && stages.Begin({"sampled.robust.exact"})) {
      SampledRobustOptions o;
      o.max_cells = kSampledRobustScanCells;
      o.control.cancel = stages.Poll("sampled.robust.exact");
      r.sampled_robust_exact =
          SampledRobustExactOmegaIntervals(box, g, *r.sampled_loop, *r.sampled, sc, o);
    }
    if (r.sampled_robust_exact && SampledRobustHasSlopes(box))
      r.sampled_robust_certified_note = std::string(kSampledRobustSlopesCertificateNote);
    if (r.sampled_robust_exact && r.sampled_robust_certified_note.empty() &&
        stages.Begin({"sampled.robust.certified"})) {
      SampledRobustCertificateOptions o;
      o.max_cells = kSampledRobustCertificateCells;
      o.control.cancel = stages.Poll("sampled.robust.certified");
      r.sampled_robust_certified = SampledRobustCertifiedOmegaIntervals(
          box, g, *r.sampled_loop, *r.sampled_robust_exact, sc, o);
    }
  }
  stages.Finish();
  return r;
}

}  // namespace adrcert
