#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

nlohmann::json CrosscheckValue(const Scenario& s, const CrosscheckSummary& r) {
  json j;
  const bool ok = r.simulated.status == SimulationResult::Status::kOk;
  const bool peak = r.peak.status != PeakBound::Status::kNotApplicable;
  json pr;
  pr["ultimate_zeta"] =
      r.lyapunov.ultimate_zeta ? JsonNumber(*r.lyapunov.ultimate_zeta) : json(nullptr);
  pr["paper_ultimate_zeta"] =
      r.lyapunov.paper_ultimate_zeta ? JsonNumber(*r.lyapunov.paper_ultimate_zeta) : json(nullptr);
  pr["ultimate_e1"] = r.lyapunov.ultimate_e1 ? JsonVector(*r.lyapunov.ultimate_e1) : json(nullptr);
  pr["peak_e1"] = peak ? JsonVector(r.peak.peak_e1) : json(nullptr);
  pr["peak_status"] = ToString(r.peak.status);
  pr["peak_note"] = r.peak.note;
  pr["peak_routes"] = peak ? json(r.peak.routes) : json(nullptr);
  {
    // The routes of the tight bound one by one (docs/theory.md §8, §12).
    json routes;
    const bool d = r.derivative_peak.status != PeakBound::Status::kNotApplicable;
    routes["derivative_e1"] = d ? JsonVector(r.derivative_peak.peak_e1) : json(nullptr);
    routes["value_e1"] = r.value.value_e1.size() ? JsonVector(r.value.value_e1) : json(nullptr);
    routes["value_reference_route"] =
        r.value.value_e1.size() ? json(r.value.reference_route) : json(nullptr);
    const bool sp = r.value.split.status == EllipsoidBound::Status::kVerified;
    routes["delta_split"] = {{"status", ToString(r.value.split.status)},
                             {"peak_e1", sp ? JsonVector(r.value.split.peak_e1) : json(nullptr)},
                             {"decay_rate", sp ? JsonVector(r.value.split.alpha) : json(nullptr)},
                             {"vertices", r.value.split.vertices},
                             {"note", r.value.split.note}};
    pr["peak_routes_detail"] = routes;
  }
  j["predicted"] = pr;
  json sim;
  sim["status"] = ToString(r.simulated.status);
  sim["tail_max_zeta_bar"] = ok ? JsonNumber(r.simulated.tail_max_zeta_bar) : json(nullptr);
  sim["tail_max_abs_e1"] = ok ? JsonVector(r.simulated.tail_max_abs_e1) : json(nullptr);
  sim["transient_factor"] = JsonNumber(r.transient_factor);
  j["simulated"] = sim;
  json ratio;
  auto vec_ratio = [&](const Eigen::VectorXd& p, const Eigen::VectorXd& q) {
    json a = json::array();
    for (Eigen::Index i = 0; i < p.size(); ++i)
      a.push_back(q[i] > 0 ? JsonNumber(p[i] / q[i]) : json(nullptr));
    return a;
  };
  ratio["ultimate_zeta"] =
      ok && r.lyapunov.ultimate_zeta && r.simulated.tail_max_zeta_bar > 0
          ? JsonNumber(*r.lyapunov.ultimate_zeta / r.simulated.tail_max_zeta_bar)
          : json(nullptr);
  ratio["ultimate_e1"] = ok && r.lyapunov.ultimate_e1
                             ? vec_ratio(*r.lyapunov.ultimate_e1, r.simulated.tail_max_abs_e1)
                             : json(nullptr);
  ratio["peak_e1"] =
      ok && peak ? vec_ratio(r.peak.peak_e1, r.simulated.tail_max_abs_e1) : json(nullptr);
  j["ratios"] = ratio;
  // null where the comparison was not made (soundness "not_checked", soundness_note says why).
  j["sound"] =
      r.soundness == CrosscheckSummary::Soundness::kNotChecked ? json(nullptr) : json(r.sound);
  j["soundness"] = ToString(r.soundness);
  j["termination"] = ToString(r.termination);
  BudgetJson(r.budget_seconds, r.budget_default, j);
  j["soundness_note"] = r.soundness_note;
  j["warnings"] = r.warnings;
  if (r.worst_case_e1) {
    const bool d = r.derivative_peak.status != PeakBound::Status::kNotApplicable;
    j["worst_case"] = {
        {"peak_e1", JsonVector(*r.worst_case_e1)},
        {"fraction_of_peak_bound",
         d ? vec_ratio(*r.worst_case_e1, r.derivative_peak.peak_e1) : json(nullptr)}};
  }
  j["scenario"] = ScenarioJson(s, s.gains);
  return j;
}

std::string CrosscheckText(const Scenario& s, const CrosscheckSummary& r) {
  std::ostringstream o;
  o << "adrcert crosscheck: " << s.source << "\n" << PlantLine(s, s.gains);
  o << "point:  omega = " << Fmt(s.gains.omega) << ", kappa = " << Fmt(s.gains.kappa)
    << "; derivative bounds from the " << r.lyapunov.inputs.source << "\n";
  o << BudgetText(r.budget_seconds, r.budget_default);
  if (r.termination == Termination::kTimeLimit)
    o << "STOPPED at the time limit: what was cut reports what it computed (a certificate "
         "search its best point, verified; the simulation is not compared)\n";
  o << "\n";
  const bool ok = r.simulated.status == SimulationResult::Status::kOk;
  const char* state = ok ? "ok"
                      : r.simulated.status == SimulationResult::Status::kTimeLimit
                          ? "STOPPED at the time limit, not compared"
                      : r.simulated.status == SimulationResult::Status::kDiverged
                          ? "DIVERGED"
                          : "INTEGRATOR FAILED";
  o << "simulated (" << state
    << "): tail max |e1| = " << (ok ? VecText(r.simulated.tail_max_abs_e1) : std::string("-"))
    << ", tail max |zeta_bar| = " << (ok ? Fmt(r.simulated.tail_max_zeta_bar) : std::string("-"))
    << "  [x1 unit]\n";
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
  o << "predicted limsup |e1| per axis [x1 unit]:\n";
  line("tight peak bound (L1/ellipse): ",
       r.peak.status != PeakBound::Status::kNotApplicable
           ? std::optional<Eigen::VectorXd>(r.peak.peak_e1)
           : std::nullopt,
       r.simulated.tail_max_abs_e1);
  o << "      [" << r.peak.note << "]\n";
  line("Lyapunov bound (sound, §8):    ", r.lyapunov.ultimate_e1, r.simulated.tail_max_abs_e1);
  o << "predicted limsup |zeta_bar| [x1 unit]:\n";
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
  if (r.soundness == CrosscheckSummary::Soundness::kSound)
    o << "\nsound: yes (every bound >= its simulated value)\n";
  else if (r.soundness == CrosscheckSummary::Soundness::kNotChecked)
    o << "\nsound: not checked (" << r.soundness_note << ")\n";
  else
    o << "\nsound: NO (some bound is below its simulated value: a bound failed)\n";
  return o.str();
}

}  // namespace adrcert
