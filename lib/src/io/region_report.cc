#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

namespace {

std::string CsvNum(const std::optional<double>& x) {
  if (!x || !std::isfinite(*x)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", *x);
  return buf;
}
}  // namespace

std::string RegionCsv(const RegionMap& map) {
  std::string out =
      "omega,kappa,spectral_abscissa,exact_stable,paper_lambda_min,paper_certified,"
      "optimized_margin,optimized_certified,sampled_spectral_radius,sampled_stable,"
      "sampled_robust_exact\n";
  // Whole κ rows only, the rows `rows_done` counts: a row a time limit stopped part way is
  // left out, its computed points too.
  const std::size_t nw = std::max<std::size_t>(map.omega.size(), 1);
  std::vector<char> whole(map.points.size() / nw + 1, 1);
  for (std::size_t k = 0; k < map.points.size(); ++k)
    if (!map.points[k].computed) whole[k / nw] = 0;
  for (std::size_t k = 0; k < map.points.size(); ++k) {
    const RegionPoint& p = map.points[k];
    if (!whole[k / nw]) continue;
    out += CsvNum(p.omega) + "," + CsvNum(p.kappa) + "," + CsvNum(p.spectral_abscissa) + "," +
           (p.exact_stable ? "1" : "0") + "," + CsvNum(p.paper_lambda_min) + "," +
           (p.paper_certified ? "1" : "0") + "," + CsvNum(p.optimized_margin) + "," +
           (p.optimized_certified ? "1" : "0") + "," + CsvNum(p.sampled_spectral_radius) + "," +
           (p.sampled_spectral_radius ? (p.sampled_stable ? "1" : "0") : "") + "," +
           (p.sampled_robust ? std::string(ToString(*p.sampled_robust)) : "") + "\n";
  }
  return out;
}

nlohmann::json RegionValue(const Scenario& s, const RegionSummary& r) {
  json j;
  j["status"] = ToString(r.termination);
  BudgetJson(r.budget_seconds, r.budget_default, j);
  j["rows_done"] = r.map.rows_done;
  j["scenario"] = ScenarioJson(s, s.gains);
  j["omega"] = json::array();
  for (double w : r.map.omega) j["omega"].push_back(JsonNumber(w));
  j["kappa"] = json::array();
  for (double k : r.map.kappa) j["kappa"].push_back(JsonNumber(k));
  // Per-field 2-D arrays, rows over κ, columns over ω.
  json alpha = json::array(), lam = json::array(), mu = json::array(), rho = json::array(),
       cert = json::array(), robust = json::array();
  const std::size_t nw = r.map.omega.size();
  for (std::size_t ik = 0; ik < r.map.kappa.size(); ++ik) {
    json a = json::array(), l = json::array(), m = json::array(), ro = json::array(),
         c = json::array(), sr = json::array();
    for (std::size_t iw = 0; iw < nw; ++iw) {
      const RegionPoint& p = r.map.points[ik * nw + iw];
      if (!p.computed) {  // not computed before the time limit
        a.push_back(nullptr);
        l.push_back(nullptr);
        m.push_back(nullptr);
        ro.push_back(nullptr);
        c.push_back(nullptr);
        sr.push_back(nullptr);
        continue;
      }
      sr.push_back(p.sampled_robust ? json(std::string(ToString(*p.sampled_robust)))
                                    : json(nullptr));
      c.push_back(p.optimized_certified);
      ro.push_back(Optional(p.sampled_spectral_radius));
      a.push_back(JsonNumber(p.spectral_abscissa));
      l.push_back(Optional(p.paper_lambda_min));
      m.push_back(Optional(p.optimized_margin));
    }
    alpha.push_back(a);
    rho.push_back(ro);
    lam.push_back(l);
    mu.push_back(m);
    cert.push_back(c);
    robust.push_back(sr);
  }
  j["exact"]["spectral_abscissa"] = alpha;
  j["paper_certificate"]["lambda_min"] = lam;
  j["optimized_certificate"]["margin"] = mu;
  j["optimized_certificate"]["certified"] = cert;  // one SDP per κ row (margins or not)
  if (!r.map.points.empty() && r.map.points.front().sampled_spectral_radius)
    j["sampled"]["spectral_radius"] = rho;  // docs/theory.md §10, in sampled mode
  const bool any_robust =
      std::any_of(r.map.points.begin(), r.map.points.end(),
                  [](const RegionPoint& p) { return p.sampled_robust.has_value(); });
  if (any_robust) j["sampled"]["robust_exact"] = robust;  // --sampled-robust
  json bk;
  bk["found"] = r.best_kappa.found;
  bk["kappa"] = r.best_kappa.found ? JsonNumber(r.best_kappa.kappa) : json(nullptr);
  bk["certified_omega_max"] =
      r.best_kappa.found ? JsonNumber(r.best_kappa.certified_omega_max) : json(nullptr);
  bk["exact_omega_max"] = r.best_kappa.found && r.best_kappa.exact_omega_max > 0
                              ? JsonNumber(r.best_kappa.exact_omega_max)
                              : json(nullptr);
  bk["evaluations"] = r.best_kappa.evaluations;
  bk["note"] = r.best_kappa.note;
  j["best_kappa"] = bk;
  json rows = json::array();
  for (const TScalingRow& t : r.omega_max_vs_T)
    rows.push_back({{"T_factor", JsonNumber(t.factor)},
                    {"T", JsonVector(t.T)},
                    {"exact_omega_max", Optional(t.exact_omega_max)},
                    {"certified_omega_max", Optional(t.certified_omega_max)}});
  j["omega_max_vs_T"] = rows;
  return j;
}

std::string RegionText(const Scenario& s, const RegionSummary& r) {
  std::ostringstream o;
  o << "adrcert region: " << s.source << "\n" << PlantLine(s, s.gains);
  int stable = 0, paper = 0, opt = 0, computed = 0, sampled = 0, robust = 0, robust_asked = 0;
  for (const RegionPoint& p : r.map.points) {
    robust += p.sampled_robust == Verdict::kProved;
    robust_asked += p.sampled_robust.has_value();
    computed += p.computed;
    stable += p.exact_stable;
    paper += p.paper_certified;
    opt += p.optimized_certified;
    sampled += p.sampled_stable;
  }
  o << BudgetText(r.budget_seconds, r.budget_default);
  o << "grid: " << r.map.omega.size() << " omega in [" << Fmt(r.map.omega.front()) << ", "
    << Fmt(r.map.omega.back()) << "] x " << r.map.kappa.size() << " kappa in ["
    << Fmt(r.map.kappa.front()) << ", " << Fmt(r.map.kappa.back()) << "] (log-spaced)\n";
  if (r.termination == Termination::kTimeLimit)
    o << "STOPPED at the time limit: " << r.map.rows_done << " of " << r.map.kappa.size()
      << " kappa rows computed" << (r.omega_max_vs_T.empty() ? "; omega_max-vs-T not run" : "")
      << "\n";
  o << "points: " << computed;
  if (computed != static_cast<int>(r.map.points.size())) o << " of " << r.map.points.size();
  if (!r.map.points.empty() && r.map.points.front().sampled_spectral_radius)
    o << "; sampled loop stable " << sampled << " (rho(A_d) < 1 at "
      << Fmt(s.simulation.sample_rate) << " Hz)";
  if (robust_asked > 0)
    o << "; sampled loop proved at every plant of the box " << robust << " of " << robust_asked;
  o << "; exactly stable " << stable << "; optimized certificate " << opt << "; paper certificate "
    << paper << "\n\n";
  if (r.best_kappa.found) {
    o << "kappa maximizing the certified omega_max: kappa = " << Fmt(r.best_kappa.kappa)
      << ", certified omega_max = " << Fmt(r.best_kappa.certified_omega_max) << " rad/s";
    if (r.best_kappa.exact_omega_max > 0)
      o << " (exact " << Fmt(r.best_kappa.exact_omega_max) << ", ratio "
        << Fmt(r.best_kappa.certified_omega_max / r.best_kappa.exact_omega_max, "%.3f") << ")";
    o << "\n  [" << r.best_kappa.note << ", " << r.best_kappa.evaluations << " evaluations]\n\n";
  } else {
    o << "kappa search: " << r.best_kappa.note << "\n\n";
  }
  o << "omega_max versus T (kappa = " << Fmt(s.gains.kappa) << ")";
  if (r.omega_max_vs_T.empty() && r.termination == Termination::kTimeLimit) {
    o << ": " << kNotComputedText << "\n";
    return o.str();
  }
  o << "\n  T factor   T [s]            exact omega_max   certified omega_max   ratio\n";
  for (const TScalingRow& t : r.omega_max_vs_T) {
    char line[200];
    const std::string ex = t.exact_omega_max ? Fmt(*t.exact_omega_max) : "unbounded";
    const std::string ce = t.certified_omega_max ? Fmt(*t.certified_omega_max) : "none";
    const std::string ra = t.exact_omega_max && t.certified_omega_max
                               ? Fmt(*t.certified_omega_max / *t.exact_omega_max, "%.3f")
                               : "-";
    std::snprintf(line, sizeof line, "  %-9s  %-15s  %-16s  %-20s  %s\n", Fmt(t.factor).c_str(),
                  VecText(t.T).c_str(), ex.c_str(), ce.c_str(), ra.c_str());
    o << line;
  }
  return o.str();
}

}  // namespace adrcert
