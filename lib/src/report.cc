#include "adrcert/report.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace adrcert {

namespace {
using json = nlohmann::json;

// NaN never leaves the library: a non-finite number becomes null.
json Value(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json Vec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Value(v[i]));
  return a;
}

json Mat(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return nullptr;
  json a = json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(Value(M(r, c)));
    a.push_back(row);
  }
  return a;
}

json Intervals(const IntervalSet& set) {
  json a = json::array();
  for (const Interval& iv : set.intervals)
    a.push_back(json::array({Value(iv.lo), iv.hi ? Value(*iv.hi) : json(nullptr)}));
  return a;
}

json ScenarioJson(const Scenario& s, const ScaledGains& g) {
  json j;
  j["source"] = s.source;
  j["n"] = s.n();
  j["B"] = Mat(s.plant.B);
  j["B_model"] = Mat(s.plant.B_model);
  j["T"] = Vec(s.plant.T);
  j["w_c"] = s.compensation.w_c == DisturbanceCompensation::kObserver;
  j["gains_form"] = s.gains_form == GainsForm::kScaled ? "scaled" : "physical";
  j["omega"] = Value(g.omega);
  j["kappa"] = Value(g.kappa);
  j["observer"] = json::array({Vec(g.k1), Vec(g.k2), Vec(g.k3)});
  j["controller"] = json::array({Vec(g.kp), Vec(g.kd)});
  const PhysicalGains p = ToPhysical(g);
  j["physical"] = {{"Kp", Vec(p.Kp)},
                   {"Kd", Vec(p.Kd)},
                   {"K1", Vec(p.K1)},
                   {"K2", Vec(p.K2)},
                   {"K3", Vec(p.K3)}};
  return j;
}

const char* StatusName(PaperCertificate::Status s) {
  switch (s) {
    case PaperCertificate::Status::kCertified:
      return "certified";
    case PaperCertificate::Status::kNotPositiveDefinite:
      return "not_positive_definite";
    case PaperCertificate::Status::kVerificationFailed:
      return "verification_failed";
    case PaperCertificate::Status::kNotApplicable:
      return "not_applicable";
  }
  return "unknown";
}

const char* OptStatusName(OptimizedCertificate::Status s) {
  switch (s) {
    case OptimizedCertificate::Status::kCertified:
      return "certified";
    case OptimizedCertificate::Status::kNotFound:
      return "not_found";
    case OptimizedCertificate::Status::kVerificationFailed:
      return "verification_failed";
    case OptimizedCertificate::Status::kNotApplicable:
      return "not_applicable";
  }
  return "unknown";
}

json OptimizedJson(const OptimizedCertificate& o) {
  json j;
  j["status"] = OptStatusName(o.status);
  j["certified"] = o.certified;
  j["margin"] = o.certified ? Value(o.margin) : json(nullptr);
  j["lambda_min"] = o.certified ? Value(o.lambda_min) : json(nullptr);
  j["Pc"] = o.certified ? Mat(o.Pc) : json(nullptr);
  j["Po"] = o.certified ? Mat(o.Po) : json(nullptr);
  j["QY1"] = o.certified ? Mat(o.QY1) : json(nullptr);
  j["T_cert"] = o.certified && o.T_scale ? Vec(o.T_cert) : json(nullptr);
  j["evaluations"] = o.evaluations;
  j["solver_note"] = o.solver_note;
  return j;
}

json BoundsJson(const CertifiedBounds& b) {
  json j;
  const bool v = b.margin_bounds.valid;
  j["Lambda_V"] = v ? Value(b.margin_bounds.Lambda_V) : json(nullptr);
  j["Gamma_V"] = v ? Value(b.margin_bounds.Gamma_V) : json(nullptr);
  j["ultimate_zeta"] = b.ultimate_zeta ? Value(*b.ultimate_zeta) : json(nullptr);
  j["paper_ultimate_zeta"] = b.paper_ultimate_zeta ? Value(*b.paper_ultimate_zeta) : json(nullptr);
  j["ultimate_e1"] = b.ultimate_e1 ? Vec(*b.ultimate_e1) : json(nullptr);
  j["margin_certificate"] = {
      {"valid", v},
      {"ultimate_zeta", v ? Value(b.margin_bounds.ultimate_zeta) : json(nullptr)},
      {"ultimate_e1", v ? Vec(b.margin_bounds.ultimate_e1) : json(nullptr)}};
  const bool t = b.tuned.found;
  j["bound_tuned_certificate"] = {
      {"found", t},
      {"Pc", t ? Mat(b.tuned.Pc) : json(nullptr)},
      {"Po", t ? Mat(b.tuned.Po) : json(nullptr)},
      {"Lambda_V", t ? Value(b.tuned.bounds.Lambda_V) : json(nullptr)},
      {"Gamma_V", t ? Value(b.tuned.bounds.Gamma_V) : json(nullptr)},
      {"ultimate_zeta", t ? Value(b.tuned.bounds.ultimate_zeta) : json(nullptr)},
      {"ultimate_e1", t ? Vec(b.tuned.bounds.ultimate_e1) : json(nullptr)}};
  const DerivativeBounds& d = b.inputs.d;
  j["inputs"] = {{"source", b.inputs.source},
                 {"h1a", d.h1a},
                 {"h1b", d.h1b},
                 {"h2a", d.h2a},
                 {"h2b", d.h2b},
                 {"qz1", d.qz1},
                 {"qz2", d.qz2},
                 {"qu", d.qu},
                 {"qt", d.qt},
                 {"xb1", b.inputs.xb1},
                 {"xb2", b.inputs.xb2},
                 {"xb3", b.inputs.xb3}};
  return j;
}

const char* LimitName(TimeConstantLimit::Status s) {
  switch (s) {
    case TimeConstantLimit::Status::kFound:
      return "found";
    case TimeConstantLimit::Status::kStableThroughout:
      return "stable_throughout_range";
    case TimeConstantLimit::Status::kUnstableAsTtoZero:
      return "unstable_as_T_to_0";
  }
  return "unknown";
}

std::string Fmt(double x, const char* f = "%.6g") {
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

std::string MatText(const Eigen::MatrixXd& M, const char* fmt = "%.6g") {
  std::string s = "[";
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    if (r) s += "; ";
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      if (c) s += " ";
      s += Fmt(M(r, c), fmt);
    }
  }
  return s + "]";
}

std::string IntervalsText(const IntervalSet& set) {
  if (set.empty()) return "none in [" + Fmt(set.range_lo) + ", " + Fmt(set.range_hi) + "]";
  std::string s;
  for (const Interval& iv : set.intervals) {
    if (!s.empty()) s += " U ";
    s += iv.lo == 0.0 ? "(" : "[";
    s += Fmt(iv.lo, "%.10g");
    s += ", ";
    s += iv.hi ? Fmt(*iv.hi, "%.10g") + "]" : std::string("beyond range)");
    if (iv.lo_at_range_start) s += " (lower end = range start)";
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
}  // namespace

std::string CertifyJson(const Scenario& s, const CertifyResult& r) {
  json j;
  j["scenario"] = ScenarioJson(s, r.scaled);
  json ex;
  ex["stable"] = r.exact.stable;
  ex["spectral_abscissa"] = Value(r.exact.spectral_abscissa);
  json poles = json::array();
  for (Eigen::Index i = 0; i < r.exact.poles.size(); ++i)
    poles.push_back(json::array({Value(r.exact.poles[i].real()), Value(r.exact.poles[i].imag())}));
  ex["poles"] = poles;
  ex["T_max_status"] = LimitName(r.T_limit.status);
  ex["T_max"] =
      r.T_limit.status == TimeConstantLimit::Status::kFound ? Vec(r.T_limit.T_max) : json(nullptr);
  j["exact"] = ex;

  const PaperCertificate& p = r.paper;
  json pc;
  pc["status"] = StatusName(p.status);
  pc["certified"] = p.certified;
  pc["Qc"] = Mat(p.Qc);
  pc["Qo"] = Mat(p.Qo);
  const bool have = p.status != PaperCertificate::Status::kNotApplicable;
  pc["QY1"] = have ? Mat(p.QY1) : json(nullptr);
  pc["lambda_min"] = have ? Value(p.lambda_min) : json(nullptr);
  pc["decay_margin"] = have ? Value(p.decay_margin) : json(nullptr);
  pc["Pc"] = have ? Mat(p.lyapunov.Pc) : json(nullptr);
  pc["Po"] = have ? Mat(p.lyapunov.Po) : json(nullptr);
  pc["lyapunov_residual"] =
      have ? json{{"c", Value(p.lyapunov.residual_c)}, {"o", Value(p.lyapunov.residual_o)}}
           : json(nullptr);
  pc["identity_mismatch"] = have ? Value(p.identity_mismatch) : json(nullptr);
  pc["pd_margin"] = Value(kDefaultPositiveDefiniteMargin);
  pc["scaled_lambda_min"] = have ? Value(p.check.scaled_lambda_min) : json(nullptr);
  pc["T_cert"] = have && p.T_scale ? Vec(p.T_cert) : json(nullptr);
  j["paper_certificate"] = pc;
  j["optimized_certificate"] = OptimizedJson(r.optimized);
  j["bounds"] = BoundsJson(r.bounds);
  return j.dump(2);
}

std::string CertifyText(const Scenario& s, const CertifyResult& r) {
  std::ostringstream o;
  o << "adrcert certify: " << s.source << "\n" << PlantLine(s, r.scaled);
  o << "point:  omega = " << Fmt(r.scaled.omega) << " rad/s, kappa = " << Fmt(r.scaled.kappa)
    << "  (physical Kp " << VecText(r.physical.Kp) << ", Kd " << VecText(r.physical.Kd) << ", K1 "
    << VecText(r.physical.K1) << ", K2 " << VecText(r.physical.K2) << ", K3 "
    << VecText(r.physical.K3) << ")\n\n";
  o << "exact closed loop (MATH.md §3)\n";
  o << "  stable:             " << (r.exact.stable ? "yes" : "NO") << "\n";
  o << "  spectral abscissa:  " << Fmt(r.exact.spectral_abscissa) << " 1/s\n";
  o << "  largest T:          ";
  switch (r.T_limit.status) {
    case TimeConstantLimit::Status::kFound:
      o << VecText(r.T_limit.T_max)
        << " s (these gains are stable for every T' = s*T, s <= " << Fmt(r.T_limit.scale) << ")\n";
      break;
    case TimeConstantLimit::Status::kStableThroughout:
      o << "no limit found (stable up to " << Fmt(r.T_limit.scale) << " x T)\n";
      break;
    case TimeConstantLimit::Status::kUnstableAsTtoZero:
      o << "none (unstable even as T -> 0)\n";
      break;
  }
  const PaperCertificate& p = r.paper;
  o << "\npaper certificate Q_Y1 ≻ 0 (MATH.md §6)";
  if (p.status == PaperCertificate::Status::kNotApplicable) {
    o << "\n  not applicable: the certificate theory assumes w_c = z3 and B_model = B\n";
    return o.str();
  }
  const bool identity = p.Qc.isIdentity(0.0) && p.Qo.isIdentity(0.0);
  o << (identity ? ", Qc = Qo = I\n" : ", with the scenario's Qc, Qo\n");
  o << "  certified:          " << (p.certified ? "yes" : "no") << " (" << StatusName(p.status)
    << ")\n";
  o << "  lambda_min(Q_Y1):   " << Fmt(p.lambda_min) << "\n";
  o << "  decay margin mu:    " << Fmt(p.decay_margin)
    << "  (lambda_min(Q_Y1, P); V' <= -omega*mu*V when positive)\n";
  o << "  valid for T <=      "
    << (p.T_scale ? VecText(p.T_cert) + " s" : std::string("no T (Q_Y1 fails even as T -> 0)"))
    << "\n";
  o << "  checks:             Lyapunov residuals " << Fmt(p.lyapunov.residual_c, "%.1e") << ", "
    << Fmt(p.lyapunov.residual_o, "%.1e") << "; identity Q_Y1 = -(P A_s + A_s' P)/omega to "
    << Fmt(p.identity_mismatch, "%.1e") << "\n";
  const OptimizedCertificate& q = r.optimized;
  o << "\noptimized block-diagonal certificate (MATH.md §7: any Qc, Qo > 0)\n";
  o << "  certified:          " << (q.certified ? "yes" : "no") << " (" << OptStatusName(q.status)
    << ")\n";
  if (q.certified) {
    o << "  decay margin mu:    " << Fmt(q.margin)
      << "  (V' <= -omega*mu*V; paper's: " << Fmt(p.decay_margin) << ")\n";
    o << "  lambda_min(Q_Y1):   " << Fmt(q.lambda_min) << "\n";
    o << "  Pc = " << MatText(q.Pc, "%.12g") << "\n  Po = " << MatText(q.Po, "%.12g")
      << "\n  (u-weight 1; Qc = -(Hc'Pc + Pc Hc), Qo likewise; full precision in --json)\n";
    o << "  valid for T <=      "
      << (q.T_scale ? VecText(q.T_cert) + " s" : std::string("(no T bound found)")) << "\n";
  } else {
    o << "  best decay margin:  " << Fmt(q.margin)
      << " (<= 0: no block-diagonal certificate found at this omega)\n";
  }
  const CertifiedBounds& b = r.bounds;
  o << "\nperturbation bounds (MATH.md §8; derivative bounds from the " << b.inputs.source << ")\n";
  if (b.margin_bounds.valid) {
    o << "  Lambda_V, Gamma_V:  " << Fmt(b.margin_bounds.Lambda_V) << ", "
      << Fmt(b.margin_bounds.Gamma_V) << "  (margin-optimal certificate)\n";
  } else {
    o << "  Lambda_V, Gamma_V:  no bound (" << (q.certified ? "Lambda_V <= 0" : "no certificate")
      << ")\n";
  }
  if (b.ultimate_e1) {
    o << "  limsup |e1| <=      " << VecText(*b.ultimate_e1) << "\n";
    o << "  limsup |zeta_bar| <= " << Fmt(*b.ultimate_zeta) << "  (the paper's Gamma_V/Lambda_V: "
      << Fmt(*b.paper_ultimate_zeta) << ")\n";
    o << "  (the tight L1 bound and a simulation: adrcert crosscheck)\n";
  }
  return o.str();
}

std::string BandwidthJson(const Scenario& s, const BandwidthResult& r) {
  ScaledGains g = s.scaled;
  g.kappa = r.kappa;
  json j;
  j["scenario"] = ScenarioJson(s, g);
  j["kappa"] = Value(r.kappa);
  j["omega_range"] = json::array({Value(r.exact.range_lo), Value(r.exact.range_hi)});
  json ex;
  ex["omega_intervals"] = Intervals(r.exact);
  const auto sup = r.exact.sup();
  ex["omega_max"] = sup ? Value(*sup) : json(nullptr);
  ex["omega_max_times_T"] = sup ? Vec(*sup * r.T) : json(nullptr);
  j["exact"] = ex;
  json pc;
  pc["applicable"] = r.certificate_applicable;
  pc["omega_intervals"] = Intervals(r.paper);
  pc["verification_failures"] = r.paper.verification_failures;
  j["paper_certificate"] = pc;
  json oc;
  oc["omega_intervals"] = Intervals(r.optimized);
  const auto osup = r.optimized.sup();
  oc["omega_max"] = !r.optimized.empty() && osup ? Value(*osup) : json(nullptr);
  oc["ratio_to_exact_omega_max"] =
      !r.optimized.empty() && osup && sup ? Value(*osup / *sup) : json(nullptr);
  j["optimized_certificate"] = oc;
  return j.dump(2);
}

std::string BandwidthText(const Scenario& s, const BandwidthResult& r) {
  ScaledGains g = s.scaled;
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

namespace {
json Optional(const std::optional<double>& x) { return x ? Value(*x) : json(nullptr); }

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
      "optimized_margin,optimized_certified\n";
  for (const RegionPoint& p : map.points) {
    out += CsvNum(p.omega) + "," + CsvNum(p.kappa) + "," + CsvNum(p.spectral_abscissa) + "," +
           (p.exact_stable ? "1" : "0") + "," + CsvNum(p.paper_lambda_min) + "," +
           (p.paper_certified ? "1" : "0") + "," + CsvNum(p.optimized_margin) + "," +
           (p.optimized_certified ? "1" : "0") + "\n";
  }
  return out;
}

std::string RegionJson(const Scenario& s, const RegionReport& r) {
  json j;
  j["scenario"] = ScenarioJson(s, s.scaled);
  j["omega"] = json::array();
  for (double w : r.map.omega) j["omega"].push_back(Value(w));
  j["kappa"] = json::array();
  for (double k : r.map.kappa) j["kappa"].push_back(Value(k));
  // Per-field 2-D arrays, rows over κ, columns over ω.
  json alpha = json::array(), lam = json::array(), mu = json::array();
  const std::size_t nw = r.map.omega.size();
  for (std::size_t ik = 0; ik < r.map.kappa.size(); ++ik) {
    json a = json::array(), l = json::array(), m = json::array();
    for (std::size_t iw = 0; iw < nw; ++iw) {
      const RegionPoint& p = r.map.points[ik * nw + iw];
      a.push_back(Value(p.spectral_abscissa));
      l.push_back(Optional(p.paper_lambda_min));
      m.push_back(Optional(p.optimized_margin));
    }
    alpha.push_back(a);
    lam.push_back(l);
    mu.push_back(m);
  }
  j["exact"]["spectral_abscissa"] = alpha;
  j["paper_certificate"]["lambda_min"] = lam;
  j["optimized_certificate"]["margin"] = mu;
  json bk;
  bk["found"] = r.best_kappa.found;
  bk["kappa"] = r.best_kappa.found ? Value(r.best_kappa.kappa) : json(nullptr);
  bk["certified_omega_max"] =
      r.best_kappa.found ? Value(r.best_kappa.certified_omega_max) : json(nullptr);
  bk["exact_omega_max"] = r.best_kappa.found && r.best_kappa.exact_omega_max > 0
                              ? Value(r.best_kappa.exact_omega_max)
                              : json(nullptr);
  bk["evaluations"] = r.best_kappa.evaluations;
  bk["note"] = r.best_kappa.note;
  j["best_kappa"] = bk;
  json rows = json::array();
  for (const TScalingRow& t : r.omega_max_vs_T)
    rows.push_back({{"T_factor", Value(t.factor)},
                    {"T", Vec(t.T)},
                    {"exact_omega_max", Optional(t.exact_omega_max)},
                    {"certified_omega_max", Optional(t.certified_omega_max)}});
  j["omega_max_vs_T"] = rows;
  return j.dump(2);
}

std::string RegionText(const Scenario& s, const RegionReport& r) {
  std::ostringstream o;
  o << "adrcert region: " << s.source << "\n" << PlantLine(s, s.scaled);
  int stable = 0, paper = 0, opt = 0;
  for (const RegionPoint& p : r.map.points) {
    stable += p.exact_stable;
    paper += p.paper_certified;
    opt += p.optimized_certified;
  }
  o << "grid: " << r.map.omega.size() << " omega in [" << Fmt(r.map.omega.front()) << ", "
    << Fmt(r.map.omega.back()) << "] x " << r.map.kappa.size() << " kappa in ["
    << Fmt(r.map.kappa.front()) << ", " << Fmt(r.map.kappa.back()) << "] (log-spaced)\n";
  o << "points: " << r.map.points.size() << "; exactly stable " << stable
    << "; optimized certificate " << opt << "; paper certificate " << paper << "\n\n";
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
  o << "omega_max versus T (kappa = " << Fmt(s.scaled.kappa) << ")\n";
  o << "  T factor   T [s]            exact omega_max   certified omega_max   ratio\n";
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

std::string SimulateJson(const Scenario& s, const SimulationResult& r) {
  json j;
  const bool ok = r.status == SimulationResult::Status::kOk;
  j["status"] = ok ? "ok" : "diverged";
  j["t_end"] = Value(r.t_end);
  j["mode"] = s.simulation.mode == SimulationSettings::Mode::kContinuous ? "continuous" : "sampled";
  j["steps"] = r.steps;
  if (!ok) j["message"] = r.message;
  j["ISE"] = ok ? Vec(r.ISE) : json(nullptr);
  j["ISC"] = ok ? Vec(r.ISC) : json(nullptr);
  j["max_abs_e1"] = ok ? Vec(r.max_abs_e1) : json(nullptr);
  j["tail_max_abs_e1"] = ok ? Vec(r.tail_max_abs_e1) : json(nullptr);
  j["tail_max_zeta_bar"] = ok ? Value(r.tail_max_zeta_bar) : json(nullptr);
  j["scenario"] = ScenarioJson(s, s.scaled);
  return j.dump(2);
}

std::string SimulateText(const Scenario& s, const SimulationResult& r) {
  std::ostringstream o;
  const bool sampled = s.simulation.mode == SimulationSettings::Mode::kSampled;
  o << "adrcert simulate: " << s.source << "\n" << PlantLine(s, s.scaled);
  o << "run:    " << Fmt(s.simulation.t_final) << " s, "
    << (sampled ? "sampled at " + Fmt(s.simulation.sample_rate) + " Hz (observer " +
                      (s.simulation.observer == SimulationSettings::Discretization::kZeroOrderHold
                           ? "zoh"
                           : "euler") +
                      (s.simulation.delay ? ", one-sample delay" : "") + ")"
                : "continuous (rtol " + Fmt(s.simulation.rtol) + ")")
    << ", omega = " << Fmt(s.scaled.omega) << "\n\n";
  if (r.status != SimulationResult::Status::kOk) {
    o << "status: DIVERGED at t = " << Fmt(r.t_end) << " s (" << r.message << ")\n";
    return o.str();
  }
  o << "status: ok (" << r.steps << (sampled ? " samples" : " integrator steps") << ")\n";
  o << "  ISE = int e1^2 dt:        " << VecText(r.ISE) << "\n";
  o << "  ISC = int v^2 dt:         " << VecText(r.ISC) << "\n";
  o << "  max |e1|:                 " << VecText(r.max_abs_e1) << "\n";
  o << "  max |e1|, last 25 %:      " << VecText(r.tail_max_abs_e1) << "\n";
  o << "  max |zeta_bar|, last 25 %: " << Fmt(r.tail_max_zeta_bar) << "\n";
  return o.str();
}

std::string SimulateCsv(const SimulationResult& r) {
  std::string out = "t";
  for (const std::string& c : r.columns) out += "," + c;
  out += "\n";
  char buf[40];
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.10g", r.times[k]);
    out += buf;
    for (double v : r.rows[k]) {
      std::snprintf(buf, sizeof buf, ",%.12g", v);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

std::string CrosscheckJson(const Scenario& s, const CrosscheckResult& r) {
  json j;
  const bool ok = r.simulated.status == SimulationResult::Status::kOk;
  const bool peak = r.peak.status != PeakBound::Status::kNotApplicable;
  json pr;
  pr["ultimate_zeta"] = r.lyapunov.ultimate_zeta ? Value(*r.lyapunov.ultimate_zeta) : json(nullptr);
  pr["paper_ultimate_zeta"] =
      r.lyapunov.paper_ultimate_zeta ? Value(*r.lyapunov.paper_ultimate_zeta) : json(nullptr);
  pr["ultimate_e1"] = r.lyapunov.ultimate_e1 ? Vec(*r.lyapunov.ultimate_e1) : json(nullptr);
  pr["peak_e1"] = peak ? Vec(r.peak.peak_e1) : json(nullptr);
  pr["peak_status"] = r.peak.status == PeakBound::Status::kExact       ? "exact"
                      : r.peak.status == PeakBound::Status::kSmallGain ? "small_gain"
                                                                       : "not_applicable";
  pr["peak_note"] = r.peak.note;
  j["predicted"] = pr;
  json sim;
  sim["status"] = ok ? "ok" : "diverged";
  sim["tail_max_zeta_bar"] = ok ? Value(r.simulated.tail_max_zeta_bar) : json(nullptr);
  sim["tail_max_abs_e1"] = ok ? Vec(r.simulated.tail_max_abs_e1) : json(nullptr);
  sim["transient_factor"] = Value(r.transient_factor);
  j["simulated"] = sim;
  json ratio;
  auto vec_ratio = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
    json a = json::array();
    for (Eigen::Index i = 0; i < p.size(); ++i)
      a.push_back(q[i] > 0 ? Value(p[i] / q[i]) : json(nullptr));
    return a;
  };
  ratio["ultimate_zeta"] = ok && r.lyapunov.ultimate_zeta && r.simulated.tail_max_zeta_bar > 0
                               ? Value(*r.lyapunov.ultimate_zeta / r.simulated.tail_max_zeta_bar)
                               : json(nullptr);
  ratio["ultimate_e1"] = ok && r.lyapunov.ultimate_e1
                             ? vec_ratio(*r.lyapunov.ultimate_e1, r.simulated.tail_max_abs_e1)
                             : json(nullptr);
  ratio["peak_e1"] =
      ok && peak ? vec_ratio(r.peak.peak_e1, r.simulated.tail_max_abs_e1) : json(nullptr);
  j["ratios"] = ratio;
  j["sound"] = r.sound;
  if (r.worst_case_e1) {
    j["worst_case"] = {{"peak_e1", Vec(*r.worst_case_e1)},
                       {"fraction_of_peak_bound",
                        peak ? vec_ratio(*r.worst_case_e1, r.peak.peak_e1) : json(nullptr)}};
  }
  j["scenario"] = ScenarioJson(s, s.scaled);
  return j.dump(2);
}

std::string CrosscheckText(const Scenario& s, const CrosscheckResult& r) {
  std::ostringstream o;
  o << "adrcert crosscheck: " << s.source << "\n" << PlantLine(s, s.scaled);
  o << "point:  omega = " << Fmt(s.scaled.omega) << ", kappa = " << Fmt(s.scaled.kappa)
    << "; derivative bounds from the " << r.lyapunov.inputs.source << "\n\n";
  const bool ok = r.simulated.status == SimulationResult::Status::kOk;
  o << "simulated (" << (ok ? "ok" : "DIVERGED")
    << "): tail max |e1| = " << (ok ? VecText(r.simulated.tail_max_abs_e1) : std::string("-"))
    << ", tail max |zeta_bar| = " << (ok ? Fmt(r.simulated.tail_max_zeta_bar) : std::string("-"))
    << "\n";
  if (r.transient_factor > 1e-3)
    o << "  note: the slowest mode has decayed only to " << Fmt(r.transient_factor)
      << " of its initial size when the tail starts: the tail is not yet the steady state the\n"
         "  limsup bounds describe (lengthen simulation.t_final)\n";
  o << "\n";
  auto line = [&](const std::string& name, const std::optional<Eigen::VectorXd>& pred,
                  const Eigen::VectorXd& sim) {
    o << "  " << name;
    if (!pred) {
      o << "no bound\n";
      return;
    }
    o << VecText(*pred);
    if (ok) {
      Eigen::VectorXd ratio = pred->cwiseQuotient(sim.cwiseMax(1e-300));
      o << "   (bound / simulated = " << VecText(ratio) << ")";
    }
    o << "\n";
  };
  o << "predicted limsup |e1| per axis:\n";
  line("tight peak bound (L1 norm):    ",
       r.peak.status != PeakBound::Status::kNotApplicable
           ? std::optional<Eigen::VectorXd>(r.peak.peak_e1)
           : std::nullopt,
       r.simulated.tail_max_abs_e1);
  o << "      [" << r.peak.note << "]\n";
  line("Lyapunov bound (sound, §8):    ", r.lyapunov.ultimate_e1, r.simulated.tail_max_abs_e1);
  o << "predicted limsup |zeta_bar|:\n";
  if (r.lyapunov.ultimate_zeta) {
    o << "  Lyapunov, sound:               " << Fmt(*r.lyapunov.ultimate_zeta);
    if (ok && r.simulated.tail_max_zeta_bar > 0)
      o << "   (bound / simulated = "
        << Fmt(*r.lyapunov.ultimate_zeta / r.simulated.tail_max_zeta_bar) << ")";
    o << "\n  the paper's Gamma_V/Lambda_V:  " << Fmt(*r.lyapunov.paper_ultimate_zeta)
      << "   (drops the shape of V; not a bound on its own)\n";
  } else {
    o << "  Lyapunov: no bound (no certificate, or Lambda_V <= 0)\n";
  }
  if (r.worst_case_e1)
    o << "\nworst-case input (bang-bang, sign of the impulse response): e1 = "
      << VecText(*r.worst_case_e1) << "\n";
  o << "\nsound: " << (r.sound ? "yes" : "NO") << " (every bound >= its simulated value)\n";
  return o.str();
}

std::string TuneJson(const Scenario& s, const TuneResult& r, TuneObjective obj) {
  json j;
  j["objective"] = obj == TuneObjective::kTight ? "tight" : "lyapunov";
  j["found"] = r.found;
  j["omega"] = r.found ? Value(r.omega) : json(nullptr);
  j["kappa"] = r.found ? Value(r.kappa) : json(nullptr);
  j["e1_bound"] = r.found ? Value(r.bound) : json(nullptr);
  j["start_e1_bound"] = r.start_bound > 0 ? Value(r.start_bound) : json(nullptr);
  j["evaluations"] = r.evaluations;
  j["note"] = r.note;
  j["scenario"] = ScenarioJson(s, s.scaled);
  return j.dump(2);
}

std::string TuneText(const Scenario& s, const TuneResult& r, TuneObjective obj) {
  std::ostringstream o;
  o << "adrcert tune: " << s.source << "\n" << PlantLine(s, s.scaled);
  o << "objective: minimize the " << (obj == TuneObjective::kTight ? "tight (L1)" : "Lyapunov")
    << " bound on limsup |e1| (max over axes), subject to an optimized certificate existing\n";
  o << "start:     omega = " << Fmt(s.scaled.omega) << ", kappa = " << Fmt(s.scaled.kappa)
    << ": bound " << (r.start_bound > 0 ? Fmt(r.start_bound) : std::string("none (not certified)"))
    << "\n";
  if (!r.found) {
    o << "result:    " << r.note << "\n";
    return o.str();
  }
  o << "best:      omega = " << Fmt(r.omega) << ", kappa = " << Fmt(r.kappa) << ": bound "
    << Fmt(r.bound) << "\n  [" << r.note << ", " << r.evaluations << " evaluations]\n";
  return o.str();
}

}  // namespace adrcert
