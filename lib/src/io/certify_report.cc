#include <cmath>
#include <cstdio>
#include <sstream>

#include "adrcert/io/printable.h"
#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

namespace {
std::string CertificateText(const CertifySummary& r);  // paper, optimized, bounds (below)

// A stability verdict as the text's first word.
const char* YesNo(const Outcome& v) {
  return v.proved() ? "yes" : v.refuted() ? "NO" : "UNDECIDED";
}

// The name in the text of the certificate that implied the robust exact verdict
// (CertifyVerdicts::robust_exact, decided in the library), or null.
const char* ImplyingCertificate(const Outcome& v) {
  if (v.decided_by == "robust_certificate") return "the time-varying certificate";
  if (v.decided_by == "parameter_dependent_certificate") return "the constant-T certificate";
  return nullptr;
}

json RobustJson(const RobustCertify& rc, const Outcome& verdict) {
  json j;
  j["box"] = RobustBoxJson(rc.box, rc.from_uncertainty);
  const RobustExactResult& e = rc.exact;
  json ex;
  ex["stable"] = verdict.decided() ? json(verdict.proved()) : json(nullptr);
  ex["decided_by"] = verdict.decided() ? json(verdict.decided_by) : json(nullptr);
  ex["uncovered_share"] = JsonNumber(e.stable ? 0.0 : e.uncovered_share);
  ex["cells"] = e.cells;
  ex["proof_note"] = e.proof_note;
  ex["worst_point"] = RobustPointJson(e.worst);
  ex["worst_location"] = e.worst_location;
  ex["worst_verdict"] = ToString(e.worst_verdict);
  ex["spectral_abscissa"] = JsonNumber(e.spectral_abscissa);
  ex["parameters"] = e.parameters;
  ex["evaluations"] = e.evaluations;
  ex["note"] = e.note;
  j["exact"] = ex;
  const RobustCertificate& c = rc.certified;
  json ce;
  ce["certified"] = c.certified();
  ce["status"] = ToString(c.status);
  ce["decay_rate"] = c.certified() ? JsonNumber(c.decay_rate) : json(nullptr);
  ce["decay_upper_bound"] = JsonNumber(c.decay_upper_bound);
  ce["P"] = c.certified() ? JsonMatrix(c.P) : json(nullptr);
  ce["coordinates"] = c.P_modal ? "modal: B0^-1 x1, B0^-1 x2, B0^-1 z1_hat, B0^-1 z2_hat, "
                                  "B0^-1 z3_hat, u_tilde (each per axis)"
                                : "x1, x2, z1_hat, z2_hat, z3_hat, u_tilde (each per axis)";
  ce["u_decoupled"] = c.u_decoupled;
  ce["valid_for_T_up_to"] = c.u_decoupled ? JsonVector(rc.box.T_hi) : json(nullptr);
  ce["axes_decoupled"] = c.axes_decoupled;
  ce["modal_axes"] = c.modal_axes;
  json v = json::array();
  for (const RobustVertex& x : c.vertices) {
    json p = RobustPointJson(x.point);
    p["axis"] = x.axis < 0 ? json("all") : json(x.axis);
    v.push_back(p);
  }
  ce["vertices"] = v;
  ce["margin"] = c.certified() ? JsonNumber(c.margin) : json(nullptr);
  ce["pd_margin"] = JsonNumber(kDefaultPositiveDefiniteMargin);
  ce["solver"] = "barrier";
  ce["iterations"] = c.iterations;
  ce["note"] = c.note;
  j["certified"] = ce;
  const RobustCertificate& q = rc.parameter_dependent;
  json pdj;
  pdj["status"] = ToString(q.status);
  pdj["certified"] = q.certified();
  pdj["decay_rate"] = q.certified() ? JsonNumber(q.decay_rate) : json(nullptr);
  pdj["P0"] = q.certified() ? JsonMatrix(q.P) : json(nullptr);
  pdj["P1"] = q.certified() ? JsonMatrix(q.P1) : json(nullptr);
  pdj["assumptions"] =
      "time-invariant lag T in [T_lo, T_hi], 0 < T_lo < T_hi; V = x'(P0 + P1/T)x; gain and "
      "slopes may vary in time";
  pdj["note"] = q.note;
  j["parameter_dependent"] = pdj;
  return j;
}

// The robust exact verdict's lines: the search's note, the verdict and its argument.
std::string RobustExactText(const RobustCertify& rc, const Outcome& verdict) {
  const RobustExactResult& e = rc.exact;
  std::ostringstream o;
  if (!e.note.empty()) o << "  exact: " << e.note << "\n";
  const char* implied = ImplyingCertificate(verdict);
  const std::string worst =
      !e.note.empty()
          ? std::string()
          : "worst point at " +
                std::string(e.worst_location == "edge" || e.worst_location == "interior" ? "an "
                                                                                         : "a ") +
                e.worst_location + ": " + Describe(e.worst, rc.box) + "; spectral abscissa " +
                Fmt(e.spectral_abscissa) + " 1/s";
  o << "  exact, fixed parameters: "
    << (verdict.refuted()  ? "NOT stable"
        : verdict.proved() ? "stable"
                           : "undecided");
  const std::string cover = e.proof_note.empty() ? std::string()
                                                 : "; covering: " + Fmt(100.0 * e.uncovered_share) +
                                                       " % of the box unproved, " + e.proof_note;
  if (implied)
    o << " (implied by " << implied << " below; the search alone is undecided"
      << (worst.empty() ? "" : ", its " + worst) << cover << ")";
  else if (verdict.proved() && e.proof == kInteriorByScaling)
    o << " (by the wT scaling: the nominal loop is proved stable for every omega' <= omega; "
      << worst << ")";
  else if (verdict.proved())
    o << " (every point proved: " << e.cells << " sub-box" << (e.cells == 1 ? "" : "es")
      << " covered; " << worst << ")";
  else if (!worst.empty())
    o << " (" << worst << cover << ")";
  o << "\n";
  return o.str();
}

std::string RobustText(const CertifySummary& r) {
  const RobustCertify& rc = r.robust;
  std::ostringstream o;
  o << "\nrobust (docs/theory.md §11): " << RobustBoxText(rc.box, rc.from_uncertainty) << "\n";
  const Completion& done = r.completion;
  if (done.computed("robust.exact"))
    o << RobustExactText(rc, r.verdicts.robust_exact);
  else
    o << "  exact, fixed parameters: " << kNotComputedText << "\n";
  const RobustCertificate& c = rc.certified;
  o << "  certified, time-varying: ";
  if (!done.computed("robust.certified"))
    o << kNotComputedText << "\n";
  else if (c.certified())
    o << "yes, decay rate " << Fmt(c.decay_rate) << " 1/s"
      << (std::isfinite(c.decay_upper_bound)
              ? " (at most " + Fmt(c.decay_upper_bound) + " for any common V)"
              : std::string())
      << "; " << c.note << "\n";
  else
    o << "no (" << ToString(c.status) << ": " << c.note << ")\n";
  const RobustCertificate& q = rc.parameter_dependent;
  o << "  certified, constant T:   ";
  if (!done.computed("robust.parameter_dependent"))
    o << kNotComputedText << "\n";
  else if (q.certified())
    o << "yes, decay rate " << Fmt(q.decay_rate) << " 1/s; " << q.note
      << " (assumes T constant; gain and slopes may vary)\n";
  else
    o << (q.status == RobustCertificate::Status::kNotApplicable ? "" : "no (") << q.note
      << (q.status == RobustCertificate::Status::kNotApplicable ? "" : ")") << "\n";
  return o.str();
}

std::string SideBySide(const CertifySummary& r) {
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  std::ostringstream o;
  o << "\nside by side at this (omega, kappa)\n";
  o << "  nominal exact stable:      "
    << (r.verdicts.exact.proved()    ? "yes"
        : r.verdicts.exact.refuted() ? "no"
                                     : "undecided")
    << "\n";
  const Outcome& rv = r.verdicts.robust_exact;
  o << "  robust exact stable:       "
    << (ImplyingCertificate(rv)                     ? "yes (implied by a robust certificate)"
        : rv.proved()                               ? "yes"
        : rv.refuted()                              ? "no"
        : rv.termination == Termination::kTimeLimit ? kNotComputedText
                                                    : "undecided")
    << "\n";
  o << "  paper certificate:         "
    << (r.paper.status == PaperCertificate::Status::kNotApplicable ? "not applicable"
                                                                   : yes(r.paper.certified()))
    << "\n";
  const Completion& done = r.completion;
  o << "  optimized certificate:     "
    << UnlessComputed(done, "optimized_certificate",
                      r.optimized.status == OptimizedCertificate::Status::kNotApplicable
                          ? "not applicable"
                          : yes(r.optimized.certified()))
    << "\n";
  o << "  robust certificate:        "
    << UnlessComputed(done, "robust.certified", std::string(ToString(r.robust.certified.status)))
    << "\n";
  o << "  robust, constant T:        "
    << UnlessComputed(done, "robust.parameter_dependent",
                      std::string(ToString(r.robust.parameter_dependent.status)))
    << "\n";
  if (r.sampled) {
    const auto stable = [](const Outcome& v) -> std::string {
      return v.proved()                                ? "yes"
             : v.refuted()                             ? "no"
             : v.verdict == Verdict::kNotApplicable    ? "not applicable"
             : v.termination == Termination::kTimeLimit ? std::string(kNotComputedText)
                                                        : "undecided";
    };
    const Outcome& cv = r.verdicts.sampled_robust_certified;
    o << "  sampled exact stable:      " << stable(r.verdicts.sampled) << "\n";
    o << "  sampled robust exact:      " << stable(r.verdicts.sampled_robust_exact) << "\n";
    o << "  sampled Stein certificate: "
      << UnlessComputed(done, "sampled", yes(r.sampled->stein.certified)) << "\n";
    o << "  sampled robust certified:  "
      << (cv.proved()                                 ? "certified"
          : cv.verdict == Verdict::kNotApplicable     ? "not applicable"
          : cv.termination == Termination::kTimeLimit && r.sampled->robust_certified.status.empty()
              ? std::string(kNotComputedText)
              : r.sampled->robust_certified.status)
      << "\n";
  }
  return o.str();
}
}  // namespace

namespace {

// sampled.robust (docs/json.md): the sampled loop at every fixed plant of the uncertainty box.
json SampledRobustCertifiedJson(const SampledRobustCertificate& c, const Outcome& v) {
  json x;
  x["certified"] = v.proved();
  x["status"] = v.termination == Termination::kTimeLimit && c.status.empty() ? "not_computed"
                                                                             : c.status;
  x["decided_by"] = v.proved() ? json(v.decided_by) : json(nullptr);
  x["decay_per_sample"] = v.proved() ? JsonNumber(c.decay_per_sample) : json(nullptr);
  x["margin"] = v.proved() ? JsonNumber(c.margin) : json(nullptr);
  x["P"] = v.proved() ? JsonMatrix(c.P) : json(nullptr);
  x["uncovered_share"] = v.verdict == Verdict::kNotApplicable ? json(nullptr)
                                                               : JsonNumber(c.uncovered_share);
  if (c.fail_s.size() != 0) {
    json f;
    f["B_scale"] = JsonVector(c.fail_s);
    f["T"] = JsonVector(c.fail_T);
    x["failing_point"] = f;
  } else {
    x["failing_point"] = nullptr;
  }
  x["cells"] = c.cells;
  x["evaluations"] = c.evaluations;
  x["note"] = v.termination == Termination::kTimeLimit && c.note.empty() ? v.message : c.note;
  return x;
}

std::string SampledRobustCertifiedText(const SampledRobustCertificate& c, const Outcome& v,
                                       double period) {
  if (v.termination == Termination::kTimeLimit && c.evaluations == 0) return kNotComputedText;
  if (v.proved())
    return "certified for a plant changing at every sample, V(k+1) <= (1 - " + Fmt(c.margin) +
           ") V(k): sqrt V decays at >= " +
           Fmt(-0.5 * std::log1p(-std::min(c.margin, 1.0 - 1e-16)) / period) + " 1/s (" +
           std::to_string(c.cells) + " cells)";
  if (v.verdict == Verdict::kNotApplicable)
    return "not applicable (" + (c.note.empty() ? v.message : c.note) + ")";
  return "not certified (" + c.status + (c.note.empty() ? std::string() : ": " + c.note) + ")";
}

json SampledRobustJson(const SampledRobustExact& e, const Outcome& v,
                       const SampledRobustCertificate& c, const Outcome& cv) {
  json x;
  x["stable"] = v.decided() ? json(v.proved()) : json(nullptr);
  x["verdict"] = ToString(v.verdict);
  x["decided_by"] = v.decided() ? json(v.decided_by) : json(nullptr);
  x["uncovered_share"] = v.verdict == Verdict::kNotApplicable ? json(nullptr)
                                                               : JsonNumber(e.uncovered_share);
  if (e.worst_s.size() != 0) {
    json w;
    w["B_scale"] = JsonVector(e.worst_s);
    w["T"] = JsonVector(e.worst_T);
    w["friction_slope"] = e.worst_friction.size() != 0
                              ? JsonVector(e.worst_friction)
                              : JsonVector(Eigen::VectorXd::Zero(e.worst_T.size()));
    w["spectral_radius"] = JsonNumber(e.worst_spectral_radius);
    w["verdict"] = ToString(e.worst_verdict);
    x["worst_point"] = w;
  } else {
    x["worst_point"] = nullptr;
  }
  x["cells"] = e.cells;
  x["evaluations"] = e.evaluations;
  x["parameters"] = e.parameters;
  x["note"] = v.termination == Termination::kTimeLimit && e.note.empty() ? v.message : e.note;
  json out;
  out["exact"] = x;
  out["certified"] = SampledRobustCertifiedJson(c, cv);
  return out;
}

std::string SampledRobustText(const SampledRobustExact& e, const Outcome& v) {
  std::string t;
  switch (v.verdict) {
    case Verdict::kProved:
      t = "stable at every fixed plant of the box (proved by the covering, " +
          std::to_string(e.cells) + " cells)";
      break;
    case Verdict::kRefuted:
      t = "not stable: a plant of the box is proved unstable (rho ~ " +
          Fmt(e.worst_spectral_radius) + ")";
      break;
    case Verdict::kUndecided:
      t = "undecided (" + Fmt(100.0 * e.uncovered_share, "%.3g") + " % of the box not covered" +
          (e.note.empty() ? std::string(")") : "; " + e.note + ")");
      break;
    case Verdict::kNotApplicable:
      t = "not applicable (" + (e.note.empty() ? v.message : e.note) + ")";
      break;
  }
  if (v.termination == Termination::kTimeLimit && e.cells == 0 && e.evaluations == 0)
    t = kNotComputedText;
  return t;
}

}  // namespace

nlohmann::json CertifyValue(const Scenario& s, const CertifySummary& r) {
  json j;
  j["scenario"] = ScenarioJson(s, s.gains);
  json ex;
  // Proved either way, else null ("undecided").
  ex["stable"] = r.verdicts.exact.decided() ? json(r.verdicts.exact.proved()) : json(nullptr);
  ex["verdict"] = ToString(r.exact.verdict);
  ex["decided_by"] = kHurwitzMethod;
  ex["spectral_abscissa"] = JsonNumber(r.exact.spectral_abscissa);
  json poles = json::array();
  for (Eigen::Index i = 0; i < r.exact.poles.size(); ++i)
    poles.push_back(
        json::array({JsonNumber(r.exact.poles[i].real()), JsonNumber(r.exact.poles[i].imag())}));
  ex["poles"] = poles;
  ex["T_max_status"] = ToString(r.T_limit.status);
  ex["T_max"] = r.T_limit.status == TimeConstantLimit::Status::kFound ? JsonVector(r.T_limit.T_max)
                                                                      : json(nullptr);
  // The stable set of uniformly scaled lags T' = s·T: as scale factors s and as the
  // largest lag max_i T'_i in seconds.
  ex["T_scale_intervals"] = Intervals(r.T_limit.intervals);
  ex["T_intervals"] = Intervals(r.T_limit.intervals, s.plant.T.maxCoeff());
  json tf;
  IntervalFlags(r.T_limit.intervals, tf);
  ex["T_intervals_flags"] = tf;
  j["exact"] = ex;

  const PaperCertificate& p = r.paper;
  json pc;
  pc["status"] = ToString(p.status);
  pc["certified"] = p.certified();
  pc["Qc"] = JsonMatrix(p.Qc);
  pc["Qo"] = JsonMatrix(p.Qo);
  const bool have = p.status != PaperCertificate::Status::kNotApplicable;
  pc["QY1"] = have ? JsonMatrix(p.QY1) : json(nullptr);
  pc["lambda_min"] = have ? JsonNumber(p.lambda_min) : json(nullptr);
  pc["decay_margin"] = have ? JsonNumber(p.decay_margin) : json(nullptr);
  pc["Pc"] = have ? JsonMatrix(p.lyapunov.Pc) : json(nullptr);
  pc["Po"] = have ? JsonMatrix(p.lyapunov.Po) : json(nullptr);
  pc["lyapunov_residual"] = have ? json{{"c", JsonNumber(p.lyapunov.residual_c)},
                                        {"o", JsonNumber(p.lyapunov.residual_o)}}
                                 : json(nullptr);
  pc["identity_mismatch"] = have ? JsonNumber(p.identity_mismatch) : json(nullptr);
  pc["pd_margin"] = JsonNumber(kDefaultPositiveDefiniteMargin);
  pc["scaled_lambda_min"] = have ? JsonNumber(p.check.scaled_lambda_min) : json(nullptr);
  pc["T_cert"] = have && p.T_scale ? JsonVector(p.T_cert) : json(nullptr);
  j["paper_certificate"] = pc;
  j["optimized_certificate"] = OptimizedJson(r.optimized);
  j["bounds"] = BoundsJson(r.bounds);
  j["warnings"] = r.warnings;
  if (r.sampled) {  // docs/theory.md §10, present in sampled mode (docs/json.md)
    const SampledCertify& sc = *r.sampled;
    json sm;
    sm["stable"] = r.verdicts.sampled.decided() ? json(r.verdicts.sampled.proved()) : json(nullptr);
    sm["verdict"] = ToString(sc.stability.verdict);
    sm["decided_by"] = kSteinMethod;
    sm["spectral_radius"] = JsonNumber(sc.stability.spectral_radius);
    sm["sample_period"] = JsonNumber(sc.loop.period);
    sm["observer"] = NameOf(sc.loop.observer, SimulationSettings::kDiscretizationNames);
    sm["delay"] = sc.loop.delay;
    sm["max_sample_period"] =
        sc.period_limit.status == SamplePeriodLimit::Status::kUnstableAtSmallest
            ? json(nullptr)
            : JsonNumber(sc.period_limit.period);
    sm["max_sample_period_status"] = ToString(sc.period_limit.status);
    // Every period of [range_lo, max_sample_period] proved, not only the end.
    sm["max_sample_period_interior_proved"] = sc.period_limit.interior_proved;
    sm["sample_period_intervals"] = Intervals(sc.period_limit.intervals);
    {
      json f;  // per interval: ends proved, and whether (and how) the interior is (docs/theory.md
               // §13)
      IntervalFlags(sc.period_limit.intervals, f);
      sm["sample_period_flags"] = f;
    }
    json st;
    st["certified"] = sc.stein.certified;
    st["decay_per_sample"] =
        sc.stein.certified ? JsonNumber(sc.stein.decay_per_sample) : json(nullptr);
    st["margin"] = sc.stein.certified ? JsonNumber(sc.stein.margin) : json(nullptr);
    st["relative_residual"] = JsonNumber(sc.stein.relative_residual);
    st["method"] = sc.stein.method == SteinCertificate::Method::kDecaySdp ? "decay_sdp"
                                                                          : "stein_equation";
    st["P"] = sc.stein.certified ? JsonMatrix(sc.stein.P) : json(nullptr);
    sm["stein_certificate"] = st;
    sm["robust"] = SampledRobustJson(sc.robust_exact, r.verdicts.sampled_robust_exact,
                                     sc.robust_certified, r.verdicts.sampled_robust_certified);
    j["sampled"] = sm;
  }
  j["robust"] = RobustJson(r.robust, r.verdicts.robust_exact);
  CompletionJson(r.completion, j);
  return j;
}

std::string CertifyText(const Scenario& s, const CertifySummary& r) {
  const PhysicalGains physical = s.physical();
  std::ostringstream o;
  o << "adrcert certify: " << Printable(s.source) << "\n" << PlantLine(s, s.gains);
  o << "point:  omega = " << Fmt(s.gains.omega) << " rad/s, kappa = " << Fmt(s.gains.kappa)
    << "  (physical Kp " << VecText(physical.Kp) << ", Kd " << VecText(physical.Kd) << ", K1 "
    << VecText(physical.K1) << ", K2 " << VecText(physical.K2) << ", K3 " << VecText(physical.K3)
    << ")\n";
  o << CompletionText(r.completion) << "\n";
  o << "exact closed loop (docs/theory.md §3)\n";
  o << "  stable:             " << YesNo(r.verdicts.exact) << " (proved by Lyapunov inertia)\n";
  o << "  spectral abscissa:  " << Fmt(r.exact.spectral_abscissa) << " 1/s (estimate)\n";
  o << "  stable lags:        T' = s*T for s in " << IntervalsText(r.T_limit.intervals) << "\n";
  o << "  largest T:          ";
  switch (r.T_limit.status) {
    case TimeConstantLimit::Status::kFound:
      o << VecText(r.T_limit.T_max)
        << " s (the stable interval containing the scenario's T ends at s = "
        << Fmt(r.T_limit.scale) << ")\n";
      break;
    case TimeConstantLimit::Status::kStableThroughout:
      o << "no limit found (stable up to " << Fmt(r.T_limit.scale) << " x T)\n";
      break;
    case TimeConstantLimit::Status::kScenarioUnstable:
      o << "none (the scenario's T is not in a stable interval)\n";
      break;
    case TimeConstantLimit::Status::kUndecided:
      if (r.T_limit.scale > 0.0)
        o << "undecided (the interval's end could not be bracketed by proofs; near s = "
          << Fmt(r.T_limit.scale) << ")\n";
      else
        o << "undecided (no interval holds the scenario's T, which is not proved unstable)\n";
      break;
  }
  if (r.sampled) {
    const SampledCertify& sc = *r.sampled;
    o << "\nsampled loop (docs/theory.md §10): h = " << Fmt(sc.loop.period) << " s ("
      << Fmt(1.0 / sc.loop.period) << " Hz), observer "
      << NameOf(sc.loop.observer, SimulationSettings::kDiscretizationNames)
      << (sc.loop.delay ? ", one-sample delay" : "") << "\n";
    o << "  stable:             " << YesNo(r.verdicts.sampled)
      << " (proved by the discrete inertia theorem; continuous: " << ToString(r.exact.verdict)
      << ")\n";
    o << "  spectral radius:    " << Fmt(sc.stability.spectral_radius)
      << " (estimate; per sample)\n";
    o << "  largest period:     ";
    switch (sc.period_limit.status) {
      case SamplePeriodLimit::Status::kFound:
        o << Fmt(sc.period_limit.period) << " s (" << Fmt(1.0 / sc.period_limit.period)
          << " Hz; margin " << Fmt(sc.period_limit.period / sc.loop.period, "%.3g")
          << " x the scenario's period; "
          << (sc.period_limit.interior_proved
                  ? "every shorter period down to " + Fmt(sc.period_limit.range_lo) +
                        " s proved too, by the guardian covering)\n"
                  : std::string("the end is proved, the shorter periods are scanned, not "
                                "proved)\n"));
        break;
      case SamplePeriodLimit::Status::kStableThroughout:
        o << "no limit found up to " << Fmt(sc.period_limit.period) << " s"
          << (sc.period_limit.interior_proved
                  ? " (every period from " + Fmt(sc.period_limit.range_lo) + " s proved)"
                  : std::string(" (scanned, not proved)"))
          << "\n";
        break;
      case SamplePeriodLimit::Status::kUnstableAtSmallest:
        o << "none (unstable already at h = " << Fmt(sc.period_limit.range_lo) << " s)\n";
        break;
      case SamplePeriodLimit::Status::kUndecided:
        o << "undecided near " << Fmt(sc.period_limit.period) << " s\n";
        break;
    }
    o << "  Stein certificate:  ";
    if (sc.stein.certified)
      o << "certified, V(k+1) <= (1 - " << Fmt(sc.stein.margin) << ") V(k): sqrt V decays at >= "
        << Fmt(-0.5 * std::log1p(-std::min(sc.stein.margin, 1.0 - 1e-16)) / sc.loop.period)
        << " 1/s\n";
    else
      o << "none (P or P - Ad'P Ad not proved positive definite)\n";
    o << "  uncertain plant:    "
      << SampledRobustText(sc.robust_exact, r.verdicts.sampled_robust_exact) << "\n";
    o << "  robust certificate: "
      << SampledRobustCertifiedText(sc.robust_certified, r.verdicts.sampled_robust_certified,
                                    sc.loop.period)
      << "\n";
  } else if (!r.completion.computed("sampled")) {
    o << "\nsampled loop (docs/theory.md §10): " << kNotComputedText << "\n";
  }
  o << RobustText(r);
  o << CertificateText(r);
  o << SideBySide(r);
  return o.str();
}

namespace {
std::string CertificateText(const CertifySummary& r) {
  std::ostringstream o;
  const PaperCertificate& p = r.paper;
  o << "\npaper certificate Q_Y1 ≻ 0 (docs/theory.md §6)";
  if (p.status == PaperCertificate::Status::kNotApplicable) {
    o << "\n  not applicable: the certificate theory assumes w_c = z3 and B_model = B\n";
    return o.str();
  }
  const bool identity = p.Qc.isIdentity(0.0) && p.Qo.isIdentity(0.0);
  o << (identity ? ", Qc = Qo = I\n" : ", with the scenario's Qc, Qo\n");
  o << "  certified:          " << (p.certified() ? "yes" : "no") << " (" << ToString(p.status)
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
  o << "\noptimized block-diagonal certificate (docs/theory.md §7: any Qc, Qo > 0)\n";
  if (!r.completion.computed("optimized_certificate")) {
    o << "  " << kNotComputedText
      << "\n\nperturbation bounds (docs/theory.md §8): " << kNotComputedText << "\n";
    return o.str();
  }
  o << "  certified:          " << (q.certified() ? "yes" : "no") << " (" << ToString(q.status)
    << ")\n";
  if (q.certified()) {
    o << "  decay margin mu:    " << Fmt(q.margin)
      << "  (V' <= -omega*mu*V; paper's: " << Fmt(p.decay_margin) << ")\n";
    o << "  lambda_min(Q_Y1):   " << Fmt(q.lambda_min) << "\n";
    o << "  Pc = " << MatText(q.Pc, "%.12g") << "\n  Po = " << MatText(q.Po, "%.12g")
      << "\n  (u-weight 1; Qc = -(Hc'Pc + Pc Hc), Qo likewise; full precision in the JSON "
         "report)\n";
    o << "  valid for T <=      "
      << (q.T_scale ? VecText(q.T_cert) + " s" : std::string("(no T bound found)")) << "\n";
  } else {
    o << "  best decay margin:  " << Fmt(q.margin)
      << " (<= 0: no block-diagonal certificate found at this omega)\n";
  }
  const CertifiedBounds& b = r.bounds;
  o << "\nperturbation bounds (docs/theory.md §8; derivative bounds from the " << b.inputs.source
    << ")\n";
  if (b.margin_bounds.valid) {
    o << "  Lambda_V, Gamma_V:  " << Fmt(b.margin_bounds.Lambda_V) << ", "
      << Fmt(b.margin_bounds.Gamma_V) << "  (margin-optimal certificate)\n";
  } else if (!q.certified()) {
    o << "  no bound (no certificate at this omega)\n";
  } else {
    o << "  margin-optimal certificate: Lambda_V = " << Fmt(b.margin_bounds.Lambda_V)
      << " <= 0 (Gamma_V = " << Fmt(b.margin_bounds.Gamma_V) << "): no bound from it\n";
  }
  if (b.ultimate_e1 && !b.margin_bounds.valid && b.tuned.found)
    o << "  bound-tuned certificate: Lambda_V, Gamma_V = " << Fmt(b.tuned.bounds.Lambda_V) << ", "
      << Fmt(b.tuned.bounds.Gamma_V) << " (P chosen to minimize the bound)\n";
  if (!b.ultimate_e1 && q.certified())
    o << "  no bound from either certificate (Lambda_V <= 0 for both)\n";
  if (b.ultimate_e1) {
    o << "  limsup |e1| <=      " << VecText(*b.ultimate_e1) << "  [x1 unit]\n";
    o << "  limsup |zeta_bar| <= " << Fmt(*b.ultimate_zeta) << " [x1 unit]"
      << "  (the paper's Gamma_V/Lambda_V: " << Fmt(*b.paper_ultimate_zeta) << ")\n";
    o << "  (the tight L1 bound and a simulation: adrcert crosscheck)\n";
  }
  return o.str();
}
}  // namespace

}  // namespace adrcert
