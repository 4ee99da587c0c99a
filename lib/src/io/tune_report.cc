#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

nlohmann::json TuneValue(const Scenario& s, const TuneSummary& r, TuneObjective obj) {
  json j;
  j["objective"] = obj == TuneObjective::kTight ? "tight" : "lyapunov";
  j["status"] = ToString(r.termination);
  BudgetJson(r.budget_seconds, r.budget_default, j);
  j["found"] = r.found;
  j["omega"] = r.found ? JsonNumber(r.omega) : json(nullptr);
  j["kappa"] = r.found ? JsonNumber(r.kappa) : json(nullptr);
  j["e1_bound"] = r.found ? JsonNumber(r.bound) : json(nullptr);
  j["start_e1_bound"] = r.start_bound > 0 ? JsonNumber(r.start_bound) : json(nullptr);
  j["evaluations"] = r.evaluations;
  j["note"] = r.note;
  j["scenario"] = ScenarioJson(s, s.gains);
  return j;
}

std::string TuneText(const Scenario& s, const TuneSummary& r, TuneObjective obj) {
  std::ostringstream o;
  o << "adrcert tune: " << s.source << "\n" << PlantLine(s, s.gains);
  o << "objective: minimize the " << (obj == TuneObjective::kTight ? "tight (L1)" : "Lyapunov")
    << " bound on limsup |e1| [x1 unit] (max over axes), subject to an optimized certificate "
       "existing\n";
  o << "start:     omega = " << Fmt(s.gains.omega) << ", kappa = " << Fmt(s.gains.kappa)
    << ": bound " << (r.start_bound > 0 ? Fmt(r.start_bound) : std::string("none (not certified)"))
    << "\n";
  o << BudgetText(r.budget_seconds, r.budget_default);
  if (r.termination == Termination::kTimeLimit)
    o << "STOPPED at the time limit: the best point found so far\n";
  if (!r.found) {
    o << "result:    " << r.note << "\n";
    return o.str();
  }
  o << "best:      omega = " << Fmt(r.omega) << ", kappa = " << Fmt(r.kappa) << ": bound "
    << Fmt(r.bound) << "\n  [" << r.note << ", " << r.evaluations << " evaluations]\n";
  return o.str();
}

}  // namespace adrcert
