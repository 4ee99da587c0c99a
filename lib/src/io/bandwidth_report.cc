#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>
#include <utility>

#include "adrcert/io/printable.h"
#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

namespace {
// The upper end of the sampled set's first interval when it starts at the range start.
std::optional<double> SampledOmegaMax(const IntervalSet& set) {
  if (set.empty() || !set.intervals.front().lo_at_range_start) return std::nullopt;
  return set.intervals.front().hi;
}

// The exact ω_max as the denominator of a ratio: only where the end is located (a ratio to a
// point merely proved stable below an unlocated boundary would overstate the fraction).
std::optional<double> LocatedOmegaMax(const IntervalSet& exact) {
  if (exact.empty() || !UpperEndLocated(exact.intervals.back())) return std::nullopt;
  return exact.sup();
}

// The ω_max line of an exact set: the located end, or where the proofs stopped deciding
// short of the boundary, what is proved (stable up to there) and that the end is not located.
void OmegaMaxLine(std::ostringstream& o, const char* label, const Interval& top,
                  const Eigen::VectorXd* T) {
  if (!top.hi) return;
  if (UpperEndLocated(top)) {
    o << "      " << label << " = " << Fmt(*top.hi, "%.10g") << " rad/s";
    if (T) o << ", omega_max*T = " << VecText(*top.hi * *T);
    return;
  }
  o << "      " << label << " >= " << Fmt(*top.hi, "%.10g")
    << " rad/s: proved stable up to there, but the proofs are undecided above it and no point"
       " was proved unstable, so the end is not located";
}
}  // namespace

nlohmann::json BandwidthValue(const Scenario& s, const BandwidthSummary& r) {
  ScaledGains g = s.gains;
  g.kappa = r.kappa;
  json j;
  j["scenario"] = ScenarioJson(s, g);
  j["kappa"] = JsonNumber(r.kappa);
  j["omega_range"] = json::array({JsonNumber(r.exact.range_lo), JsonNumber(r.exact.range_hi)});
  json ex;
  ex["omega_intervals"] = Intervals(r.exact);
  IntervalFlags(r.exact, ex);
  ex["decided_by"] = kHurwitzMethod;
  const auto sup = r.exact.sup();
  ex["omega_max"] = sup ? JsonNumber(*sup) : json(nullptr);
  ex["omega_max_times_T"] = sup ? JsonVector(*sup * r.T) : json(nullptr);
  j["exact"] = ex;
  json pc;
  pc["applicable"] = r.certificate_applicable;
  pc["omega_intervals"] = Intervals(r.paper);
  IntervalFlags(r.paper, pc);
  pc["verification_failures"] = r.paper.verification_failures;
  j["paper_certificate"] = pc;
  json oc;
  oc["omega_intervals"] = Intervals(r.optimized);
  IntervalFlags(r.optimized, oc);
  const auto osup = r.optimized.sup();
  oc["omega_max"] = !r.optimized.empty() && osup ? JsonNumber(*osup) : json(nullptr);
  const auto located = LocatedOmegaMax(r.exact);
  oc["ratio_to_exact_omega_max"] =
      !r.optimized.empty() && osup && located ? JsonNumber(*osup / *located) : json(nullptr);
  j["optimized_certificate"] = oc;
  j["warnings"] = r.warnings;
  if (r.sampled) {  // docs/theory.md §10, present in sampled mode (docs/json.md)
    json sm;
    sm["omega_intervals"] = Intervals(*r.sampled);
    IntervalFlags(*r.sampled, sm);
    sm["decided_by"] = kSteinMethod;
    // ω_max: the end of the stable interval reached from small ω (higher intervals, where
    // ωh is large, are listed in omega_intervals but are not a bandwidth one can tune up to).
    const auto ssup = SampledOmegaMax(*r.sampled);
    sm["omega_max"] = ssup ? JsonNumber(*ssup) : json(nullptr);
    sm["ratio_to_exact_omega_max"] = ssup && located ? JsonNumber(*ssup / *located) : json(nullptr);
    sm["sample_period"] = JsonNumber(r.sampled_loop->period);
    sm["observer"] = NameOf(r.sampled_loop->observer, SimulationSettings::kDiscretizationNames);
    sm["delay"] = r.sampled_loop->delay;
    // docs/theory.md §10, "The uncertain sampled loop": the box's sampled sets.
    json sr;
    const auto robust_set = [&](const std::optional<IntervalSet>& set, const char* method,
                                const std::optional<double>& of, const char* ratio_key) {
      json x;
      x["omega_intervals"] = set ? Intervals(*set) : json(nullptr);
      if (set) IntervalFlags(*set, x);
      x["decided_by"] = set ? json(method) : json(nullptr);
      const auto e = set ? SampledOmegaMax(*set) : std::nullopt;
      x["omega_max"] = e ? JsonNumber(*e) : json(nullptr);
      x[ratio_key] = e && of ? JsonNumber(*e / *of) : json(nullptr);
      return std::make_pair(x, e);
    };
    const auto [sre, sre_max] = robust_set(r.sampled_robust_exact, "stein_covering", ssup,
                                     "ratio_to_sampled_omega_max");
    sr["applicable"] = r.sampled_robust_note.empty();
    sr["note"] = r.sampled_robust_note;
    sr["exact"] = sre;
    // The certified set's ω_max: the end of its first interval, inside the robust exact set's
    // interval from small ω (at the smallest ωh the covering cannot certify: the set may start
    // above the range).
    json src = robust_set(r.sampled_robust_certified, "common_stein_covering", sre_max,
                          "ratio_to_sampled_robust_exact_omega_max")
                   .first;
    std::optional<double> src_max;
    if (r.sampled_robust_certified && !r.sampled_robust_certified->empty() && sre_max) {
      const std::optional<double>& hi = r.sampled_robust_certified->intervals.front().hi;
      if (hi && *hi <= *sre_max) src_max = hi;
    }
    src["omega_max"] = src_max ? JsonNumber(*src_max) : json(nullptr);
    src["ratio_to_sampled_robust_exact_omega_max"] =
        src_max ? JsonNumber(*src_max / *sre_max) : json(nullptr);
    src["note"] = r.sampled_robust_certified_note;
    sr["certified"] = src;
    sm["robust"] = sr;
    j["sampled"] = sm;
  }
  // docs/theory.md §11 (docs/json.md robust.exact / robust.certified)
  json rb, re, rc;
  rb["box_source"] = r.robust_from_uncertainty ? "uncertainty" : "default";
  re["omega_intervals"] = Intervals(r.robust_exact);
  IntervalFlags(r.robust_exact, re);
  const bool covered =
      !r.robust_exact.empty() &&
      std::all_of(r.robust_exact.intervals.begin(), r.robust_exact.intervals.end(),
                  [](const Interval& iv) { return iv.interior == kInteriorByCovering; });
  re["decided_by"] = r.robust_exact_by_scaling ? "omega_T_scaling"
                     : covered                 ? "branch_and_bound"
                                               : "corners_and_local_search";
  const auto rsup = r.robust_exact.sup();
  re["omega_max"] = !r.robust_exact.empty() && rsup ? JsonNumber(*rsup) : json(nullptr);
  re["ratio_to_exact_omega_max"] =
      !r.robust_exact.empty() && rsup && located ? JsonNumber(*rsup / *located) : json(nullptr);
  rc["omega_intervals"] = Intervals(r.robust_certified);
  IntervalFlags(r.robust_certified, rc);
  const auto csup = r.robust_certified.sup();
  rc["omega_max"] = !r.robust_certified.empty() && csup ? JsonNumber(*csup) : json(nullptr);
  rc["ratio_to_robust_exact_omega_max"] =
      !r.robust_certified.empty() && csup && rsup ? JsonNumber(*csup / *rsup) : json(nullptr);
  rb["exact"] = re;
  rb["certified"] = rc;
  json rp;
  rp["applicable"] = r.robust_parameter_dependent_applicable;
  rp["omega_intervals"] = Intervals(r.robust_parameter_dependent);
  IntervalFlags(r.robust_parameter_dependent, rp);
  const auto psup = r.robust_parameter_dependent.sup();
  rp["omega_max"] =
      !r.robust_parameter_dependent.empty() && psup ? JsonNumber(*psup) : json(nullptr);
  rp["assumptions"] = "time-invariant lag; V = x'(P0 + P1/T)x";
  rb["parameter_dependent"] = rp;
  j["robust"] = rb;
  CompletionJson(r.completion, j);
  return j;
}

std::string BandwidthText(const Scenario& s, const BandwidthSummary& r) {
  ScaledGains g = s.gains;
  g.kappa = r.kappa;
  std::ostringstream o;
  o << "adrcert bandwidth: " << Printable(s.source) << "\n" << PlantLine(s, g);
  o << "searched omega in [" << Fmt(r.exact.range_lo) << ", " << Fmt(r.exact.range_hi)
    << "] rad/s\n";
  const Completion& done = r.completion;
  o << CompletionText(done) << "\n";
  o << "  exact stable set (docs/theory.md §3): " << IntervalsText(r.exact) << "\n";
  const auto located = LocatedOmegaMax(r.exact);
  if (!r.exact.empty() && r.exact.intervals.back().hi) {
    OmegaMaxLine(o, "omega_max", r.exact.intervals.back(), &r.T);
    o << "\n";
  }
  if (r.sampled) {
    o << "  sampled stable set (§10, " << Fmt(1.0 / r.sampled_loop->period) << " Hz, "
      << NameOf(r.sampled_loop->observer, SimulationSettings::kDiscretizationNames)
      << (r.sampled_loop->delay ? ", delay" : "") << "): " << IntervalsText(*r.sampled) << "\n";
    if (const auto ssup = SampledOmegaMax(*r.sampled)) {
      if (UpperEndLocated(r.sampled->intervals.front())) {
        o << "      sampled omega_max = " << Fmt(*ssup, "%.10g")
          << " rad/s (end of the stable interval from small omega)";
        if (located)
          o << " = " << Fmt(100.0 * *ssup / *located, "%.1f") << " % of the continuous omega_max";
      } else {
        OmegaMaxLine(o, "sampled omega_max", r.sampled->intervals.front(), nullptr);
      }
      o << "\n";
    }
    const auto line = [&](const char* label, const char* key,
                          const std::optional<IntervalSet>& set) {
      o << label;
      if (!r.sampled_robust_note.empty())
        o << "not applicable (" << r.sampled_robust_note << ")";
      else if (!done.computed(key) || !set)
        o << kNotComputedText;
      else
        o << IntervalsText(*set, done.cut(key));
      o << "\n";
    };
    line("  sampled robust exact set (§10, every fixed plant of the box): ",
         "sampled.robust.exact", r.sampled_robust_exact);
    if (r.sampled_robust_note.empty() && !r.sampled_robust_certified_note.empty())
      o << "  sampled robust certified set (§10, one V for the plant switching inside the box): "
           "not applicable ("
        << r.sampled_robust_certified_note << ")\n";
    else
      line("  sampled robust certified set (§10, one V for the plant switching inside the box): ",
           "sampled.robust.certified", r.sampled_robust_certified);
  } else if (!done.computed("sampled")) {
    o << "  sampled stable set (§10): " << kNotComputedText << "\n";
  }
  const bool identity = s.weights.Qc.isIdentity(0.0) && s.weights.Qo.isIdentity(0.0);
  o << "  paper certificate Q_Y1 ≻ 0 (§6" << (identity ? ", Qc = Qo = I" : ", scenario Qc, Qo")
    << "): ";
  if (!done.computed("paper_certificate"))
    o << kNotComputedText << "\n";
  else if (!r.certificate_applicable)
    o << "not applicable (needs w_c = z3 and B_model = B)\n";
  else
    o << IntervalsText(r.paper) << "\n";
  o << "  optimized certificate (§7, any Qc, Qo): ";
  if (!done.computed("optimized_certificate")) {
    o << kNotComputedText << "\n";
  } else if (!r.certificate_applicable) {
    o << "not applicable\n";
  } else {
    o << IntervalsText(r.optimized) << "\n";
    const auto osup = r.optimized.sup();
    if (!r.optimized.empty() && osup && located)
      o << "      certified omega_max = " << Fmt(*osup, "%.10g")
        << " rad/s = " << Fmt(100.0 * *osup / *located, "%.1f") << " % of the exact omega_max\n";
    else if (!r.optimized.empty() && osup && r.exact.sup())  // a finite end, not located
      o << "      certified omega_max = " << Fmt(*osup, "%.10g")
        << " rad/s (proved stable: a certified omega is; the exact end is not located)\n";
  }
  o << "  robust exact set (§11, every fixed point of the box): "
    << UnlessComputed(done, "robust.exact", IntervalsText(r.robust_exact, done.cut("robust.exact")))
    << "\n";
  o << "  robust certified set (§11, one V for the whole box):  "
    << UnlessComputed(done, "robust.certified",
                      IntervalsText(r.robust_certified, done.cut("robust.certified")))
    << "\n";
  if (const auto csup = r.robust_certified.sup(); csup && !r.robust_certified.empty()) {
    o << "      robust certified omega_max = " << Fmt(*csup, "%.10g") << " rad/s";
    if (const auto rsup = r.robust_exact.sup(); rsup && !r.robust_exact.empty())
      o << " = " << Fmt(100.0 * *csup / *rsup, "%.1f") << " % of the robust exact omega_max";
    o << "\n";
  }
  if (r.robust_parameter_dependent_applicable)
    o << "  robust, constant T (V affine in 1/T):               "
      << UnlessComputed(
             done, "robust.parameter_dependent",
             IntervalsText(r.robust_parameter_dependent, done.cut("robust.parameter_dependent")))
      << "\n";
  o << "      (box: "
    << (r.robust_from_uncertainty ? "the scenario's uncertainty" : "B as given, every lag up to T")
    << "; certify shows its vertices and worst point)\n";
  if (r.paper.verification_failures > 0)
    o << "  warning: " << r.paper.verification_failures
      << " certified interval(s) failed independent re-verification and were dropped\n";
  return o.str();
}

}  // namespace adrcert
