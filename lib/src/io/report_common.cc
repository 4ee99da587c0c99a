#include "report_common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace adrcert::internal {

// No interval is reported open to infinity (hi = null): stability or a certificate for
// ω → ∞ is never proved, so an interval that holds at the top of the searched range ends
// there and the set says open_at_range_end (IntervalFlags).
json Intervals(const IntervalSet& set, double scale) {
  json a = json::array();
  for (const Interval& iv : set.intervals)
    a.push_back(
        json::array({JsonNumber(scale * iv.lo), JsonNumber(scale * iv.hi.value_or(set.range_hi))}));
  return a;
}

void IntervalFlags(const IntervalSet& set, json& j) {
  j["open_at_range_end"] = !set.intervals.empty() && !set.intervals.back().hi;
  json v = json::array(), w = json::array(), ip = json::array(), by = json::array(),
       from = json::array();
  for (const Interval& iv : set.intervals) {
    v.push_back(iv.verified);
    w.push_back(JsonNumber(iv.bracket));
    ip.push_back(!iv.interior.empty());
    by.push_back(iv.interior.empty() ? json(nullptr) : json(std::string(iv.interior)));
    from.push_back(iv.interior.empty() ? json(nullptr)
                                       : JsonNumber(std::max(iv.lo, iv.interior_from)));
  }
  j["ends_verified"] = v;
  j["end_brackets"] = w;  // relative width of each interval's widest end bracket
  // docs/theory.md §13: whether every point between the ends is proved, and by which argument.
  j["interior_proved"] = ip;
  j["interior_proof"] = by;
  j["interior_proved_from"] = from;  // the proved part is [this, the interval's upper end]
  j["undecided"] = set.undecided;
}

namespace {
json Pairs(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  json a = json::array();
  for (Eigen::Index i = 0; i < lo.size(); ++i)
    a.push_back(json::array({JsonNumber(lo[i]), JsonNumber(hi[i])}));
  return a;
}
std::string PairsText(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  std::string t;
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (i) t += ", ";
    if (lo[i] == hi[i]) {
      t += Fmt(lo[i]);
    } else {
      t += '[';
      t += Fmt(lo[i]);
      t += ", ";
      t += Fmt(hi[i]);
      t += ']';
    }
  }
  if (lo.size() > 1) {
    t.insert(t.begin(), '(');
    t += ')';
  }
  return t;
}
}  // namespace

json RobustBoxJson(const RobustBox& box, bool from_uncertainty) {
  json j;
  j["source"] = from_uncertainty ? "uncertainty" : "default";
  j["B_reference"] = JsonMatrix(box.B_ref);  // B = diag(s)·B_reference
  j["B_scale"] = Pairs(box.s_lo, box.s_hi);
  j["B_scale_common"] = box.s_common;
  j["T"] = Pairs(box.T_lo, box.T_hi);
  j["friction_slope"] = Pairs(box.friction_lo, box.friction_hi);
  j["compensation_slope"] = Pairs(box.compensation_lo, box.compensation_hi);
  return j;
}

json RobustPointJson(const RobustPoint& p) {
  json j;
  j["s"] = JsonVector(p.s);
  j["T"] = JsonVector(p.tau.cwiseInverse());
  j["friction_slope"] = JsonVector(p.friction);
  j["compensation_secant"] = JsonVector(p.secant);
  j["compensation_slope"] = JsonVector(p.slope);
  return j;
}

std::string RobustBoxText(const RobustBox& box, bool from_uncertainty) {
  std::string t = "s ";
  t += PairsText(box.s_lo, box.s_hi);
  if (!box.s_common) t += " per axis";
  t += ", T ";
  t += PairsText(box.T_lo, box.T_hi);
  t += " s";
  if ((box.friction_lo.array() != 0.0).any() || (box.friction_hi.array() != 0.0).any())
    t += ", friction slope " + PairsText(box.friction_lo, box.friction_hi);
  if ((box.compensation_lo.array() != 0.0).any() || (box.compensation_hi.array() != 0.0).any())
    t += ", compensation slope " + PairsText(box.compensation_lo, box.compensation_hi);
  return t + (from_uncertainty ? " (scenario's uncertainty)"
                               : " (default: B as given, every lag up to T)");
}

json ScenarioJson(const Scenario& s, const ScaledGains& g) {
  json j;
  j["source"] = s.source;
  j["n"] = s.n();
  j["B"] = JsonMatrix(s.plant.B);
  j["B_model"] = JsonMatrix(s.plant.B_model);
  j["T"] = JsonVector(s.plant.T);
  if (s.uncertainty) {
    json u;
    const Uncertainty& x = *s.uncertainty;
    u["B_scale"] = x.has_B_scale() ? Pairs(x.B_scale_lo, x.B_scale_hi) : json(nullptr);
    u["T"] = x.has_T() ? Pairs(x.T_lo, x.T_hi) : json(nullptr);
    j["uncertainty"] = u;
  }
  j["w_c"] = s.compensation.w_c == DisturbanceCompensation::kObserver;
  j["gains_form"] = ToString(s.gains_form);
  j["omega"] = JsonNumber(g.omega);
  j["kappa"] = JsonNumber(g.kappa);
  j["observer"] = json::array({JsonVector(g.k1), JsonVector(g.k2), JsonVector(g.k3)});
  j["controller"] = json::array({JsonVector(g.kp), JsonVector(g.kd)});
  const PhysicalGains p = ToPhysical(g);
  j["physical"] = {{"Kp", JsonVector(p.Kp)},
                   {"Kd", JsonVector(p.Kd)},
                   {"K1", JsonVector(p.K1)},
                   {"K2", JsonVector(p.K2)},
                   {"K3", JsonVector(p.K3)}};
  return j;
}

json OptimizedJson(const OptimizedCertificate& o) {
  json j;
  j["status"] = ToString(o.status);
  j["certified"] = o.certified();
  // The certificate's numbers: null without a certificate.
  const std::pair<const char*, json> numbers[] = {
      {"margin", JsonNumber(o.margin)},
      {"lambda_min", JsonNumber(o.lambda_min)},
      {"Pc", JsonMatrix(o.Pc)},
      {"Po", JsonMatrix(o.Po)},
      {"QY1", JsonMatrix(o.QY1)},
      {"T_cert", o.T_scale ? JsonVector(o.T_cert) : json(nullptr)}};
  for (const auto& [key, value] : numbers) j[key] = o.certified() ? value : json(nullptr);
  j["evaluations"] = o.evaluations;
  j["solver_note"] = o.solver_note;
  return j;
}

json BoundsJson(const CertifiedBounds& b) {
  json j;
  const bool v = b.margin_bounds.valid;
  j["Lambda_V"] = v ? JsonNumber(b.margin_bounds.Lambda_V) : json(nullptr);
  j["Gamma_V"] = v ? JsonNumber(b.margin_bounds.Gamma_V) : json(nullptr);
  j["ultimate_zeta"] = b.ultimate_zeta ? JsonNumber(*b.ultimate_zeta) : json(nullptr);
  j["paper_ultimate_zeta"] =
      b.paper_ultimate_zeta ? JsonNumber(*b.paper_ultimate_zeta) : json(nullptr);
  j["ultimate_e1"] = b.ultimate_e1 ? JsonVector(*b.ultimate_e1) : json(nullptr);
  j["margin_certificate"] = {
      {"valid", v},
      {"ultimate_zeta", v ? JsonNumber(b.margin_bounds.ultimate_zeta) : json(nullptr)},
      {"ultimate_e1", v ? JsonVector(b.margin_bounds.ultimate_e1) : json(nullptr)}};
  const bool t = b.tuned.found;
  j["bound_tuned_certificate"] = {
      {"found", t},
      {"Pc", t ? JsonMatrix(b.tuned.Pc) : json(nullptr)},
      {"Po", t ? JsonMatrix(b.tuned.Po) : json(nullptr)},
      {"Lambda_V", t ? JsonNumber(b.tuned.bounds.Lambda_V) : json(nullptr)},
      {"Gamma_V", t ? JsonNumber(b.tuned.bounds.Gamma_V) : json(nullptr)},
      {"ultimate_zeta", t ? JsonNumber(b.tuned.bounds.ultimate_zeta) : json(nullptr)},
      {"ultimate_e1", t ? JsonVector(b.tuned.bounds.ultimate_e1) : json(nullptr)}};
  // The derivative bounds by their declared field list (derivative_bounds.h).
  json in = JsonFieldWriter::Write(b.inputs.d);
  in["source"] = b.inputs.source;
  in["xb1"] = b.inputs.xb1;
  in["xb2"] = b.inputs.xb2;
  in["xb3"] = b.inputs.xb3;
  j["inputs"] = in;
  return j;
}

std::string Fmt(double x, const char* f) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string VecText(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (i) s += ", ";
    s += Fmt(v[i]);
  }
  return s + "]";
}

std::string Dump(const json& j) { return j.dump(2, ' ', false, json::error_handler_t::replace); }

}  // namespace adrcert::internal

namespace adrcert {

nlohmann::json ScenarioEchoValue(const Scenario& s) { return internal::ScenarioJson(s, s.gains); }
nlohmann::json OptimizedCertificateValue(const OptimizedCertificate& c) {
  return internal::OptimizedJson(c);
}

// Every report's JSON text: its object, printed.
using internal::Dump;
std::string ScenarioEchoJson(const Scenario& s) { return Dump(ScenarioEchoValue(s)); }
std::string OptimizedCertificateJson(const OptimizedCertificate& c) {
  return Dump(OptimizedCertificateValue(c));
}
std::string CertifyJson(const Scenario& s, const CertifySummary& r) {
  return Dump(CertifyValue(s, r));
}
std::string BandwidthJson(const Scenario& s, const BandwidthSummary& r) {
  return Dump(BandwidthValue(s, r));
}
std::string RegionJson(const Scenario& s, const RegionSummary& r) {
  return Dump(RegionValue(s, r));
}
std::string SimulateJson(const Scenario& s, const SimulationResult& r) {
  return Dump(SimulateValue(s, r));
}
std::string CrosscheckJson(const Scenario& s, const CrosscheckSummary& r) {
  return Dump(CrosscheckValue(s, r));
}
std::string TuneJson(const Scenario& s, const TuneSummary& r, TuneObjective obj) {
  return Dump(TuneValue(s, r, obj));
}

}  // namespace adrcert

namespace adrcert::internal {

std::string MatText(const Eigen::MatrixXd& M, const char* fmt) {
  // Entries below 64 ε · max|M| are round-off of a zero (e.g. -5e-162 beside entries of
  // order 1): printed as 0. The JSON reports keep every entry at full precision.
  const double floor = M.size() ? 64.0 * 2.220446049250313e-16 * M.cwiseAbs().maxCoeff() : 0.0;
  std::string s = "[";
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    if (r) s += "; ";
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      if (c) s += " ";
      s += std::abs(M(r, c)) < floor ? std::string("0") : Fmt(M(r, c), fmt);
    }
  }
  return s + "]";
}

std::string IntervalsText(const IntervalSet& set, bool cut_short) {
  if (set.empty() && set.undecided > 0)
    return "none proved in [" + Fmt(set.range_lo) + ", " + Fmt(set.range_hi) + "] (" +
           std::to_string(set.undecided) + (set.undecided == 1 ? " interval" : " intervals") +
           (cut_short ? " of the scan undecided: the time budget ran out first)"
                      : " of the scan undecided: too close to the stability boundary for the "
                        "proof)");
  if (set.empty()) return "none in [" + Fmt(set.range_lo) + ", " + Fmt(set.range_hi) + "]";
  std::string s;
  for (const Interval& iv : set.intervals) {
    if (!s.empty()) s += " U ";
    s += iv.lo == 0.0 ? "(" : "[";
    s += Fmt(iv.lo, "%.10g");
    s += ", ";
    s += iv.hi ? Fmt(*iv.hi, "%.10g") + "]" : std::string("beyond range)");
    if (iv.lo_at_range_start) s += " (lower end = range start)";
    if (iv.interior.empty() && !iv.verified)
      s += " (not proved: found by the search; ends and points between undecided)";
    else if (iv.interior.empty())
      s += " (interior undecided: ends proved, points between scanned)";
    else if (iv.interior_from > iv.lo && iv.interior == kInteriorByGuardian)
      s += " (proved from " + Fmt(iv.interior_from, "%.10g") +
           " by the guardian covering; below, interior undecided: scanned)";
    else if (iv.interior_from > iv.lo)
      s += " (proved from " + Fmt(iv.interior_from) + "; below, the wT -> 0 limit)";
  }
  return s;
}

std::string PlantLine(const Scenario& s, const ScaledGains& g) {
  std::ostringstream o;
  o << "plant:  n = " << s.n() << ", B = " << MatText(s.plant.B);
  if (!s.plant.model_matches()) o << ", B_model = " << MatText(s.plant.B_model);
  o << ", T = " << VecText(s.plant.T) << " s, w_c = "
    << (s.compensation.w_c == DisturbanceCompensation::kObserver ? "z3 (ADRC)" : "off") << "\n";
  o << "gains:  observer K1..K3 = " << VecText(g.k1) << " " << VecText(g.k2) << " " << VecText(g.k3)
    << ", controller Kp, Kd = " << VecText(g.kp) << " " << VecText(g.kd)
    << " (scaled), kappa = " << Fmt(g.kappa) << "\n";
  return o.str();
}
void BudgetJson(double budget_seconds, bool budget_default, json& j) {
  j["budget_seconds"] = std::isfinite(budget_seconds) ? json(budget_seconds) : json(nullptr);
  j["budget_default"] = budget_default;
}

std::string BudgetText(double budget_seconds, bool budget_default) {
  if (!std::isfinite(budget_seconds)) return {};
  return "time budget: " + Fmt(budget_seconds) + " s" +
         (budget_default ? " (the default beyond 8 axes; --max-seconds sets it)" : "") + "\n";
}

void CompletionJson(const Completion& c, json& j) {
  j["termination"] = ToString(c.termination);
  BudgetJson(c.budget_seconds, c.budget_default, j);
  j["not_computed"] = c.not_computed;
  j["cut_short"] = c.cut_short;
  for (const std::string& section : c.not_computed) {
    const std::size_t dot = section.find('.');
    if (dot == std::string::npos)
      j[section] = nullptr;
    else
      j[section.substr(0, dot)][section.substr(dot + 1)] = nullptr;
  }
}

std::string CompletionText(const Completion& c) {
  std::string s = BudgetText(c.budget_seconds, c.budget_default);
  if (!c.cut_short.empty()) {
    s += "time limit reached inside a stage; cut short (its unproved parts undecided):";
    for (std::size_t i = 0; i < c.cut_short.size(); ++i)
      s += (i == 0 ? " " : ", ") + c.cut_short[i];
    s += "\n";
  }
  if (c.not_computed.empty()) return s;
  s += "time limit reached (checked between stages); not computed:";
  for (std::size_t i = 0; i < c.not_computed.size(); ++i)
    s += (i == 0 ? " " : ", ") + c.not_computed[i];
  return s + "\n";
}

std::string UnlessComputed(const Completion& c, std::string_view section, std::string text) {
  return c.computed(section) ? std::move(text) : std::string(kNotComputedText);
}

}  // namespace adrcert::internal
