#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

std::string BandwidthJson(const Scenario& s, const BandwidthResult& r) {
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
  oc["ratio_to_exact_omega_max"] =
      !r.optimized.empty() && osup && sup ? JsonNumber(*osup / *sup) : json(nullptr);
  j["optimized_certificate"] = oc;
  j["warnings"] = r.warnings;
  return Dump(j);
}

std::string BandwidthText(const Scenario& s, const BandwidthResult& r) {
  ScaledGains g = s.gains;
  g.kappa = r.kappa;
  std::ostringstream o;
  o << "adrcert bandwidth: " << s.source << "\n" << PlantLine(s, g);
  o << "searched omega in [" << Fmt(r.exact.range_lo) << ", " << Fmt(r.exact.range_hi)
    << "] rad/s\n\n";
  o << "  exact stable set (MATH.md §3):        " << IntervalsText(r.exact) << "\n";
  if (const auto sup = r.exact.sup())
    o << "      omega_max = " << Fmt(*sup, "%.10g")
      << " rad/s, omega_max*T = " << VecText(*sup * r.T) << "\n";
  const bool identity = s.weights.Qc.isIdentity(0.0) && s.weights.Qo.isIdentity(0.0);
  o << "  paper certificate Q_Y1 ≻ 0 (§6" << (identity ? ", Qc = Qo = I" : ", scenario Qc, Qo")
    << "): ";
  if (!r.certificate_applicable)
    o << "not applicable (needs w_c = z3 and B_model = B)\n";
  else
    o << IntervalsText(r.paper) << "\n";
  o << "  optimized certificate (§7, any Qc, Qo): ";
  if (!r.certificate_applicable) {
    o << "not applicable\n";
  } else {
    o << IntervalsText(r.optimized) << "\n";
    const auto osup = r.optimized.sup();
    if (!r.optimized.empty() && osup && r.exact.sup())
      o << "      certified omega_max = " << Fmt(*osup, "%.10g")
        << " rad/s = " << Fmt(100.0 * *osup / *r.exact.sup(), "%.1f")
        << " % of the exact omega_max\n";
  }
  if (r.paper.verification_failures > 0)
    o << "  warning: " << r.paper.verification_failures
      << " certified interval(s) failed independent re-verification and were dropped\n";
  return o.str();
}

}  // namespace adrcert
