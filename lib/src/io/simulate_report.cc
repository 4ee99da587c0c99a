#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

nlohmann::json SimulateValue(const Scenario& s, const SimulationResult& r) {
  json j;
  // Metrics exist for a complete run, and over [0, t_end] for one stopped at its time limit.
  const bool ok =
      r.status == SimulationResult::Status::kOk || r.status == SimulationResult::Status::kTimeLimit;
  j["status"] = ToString(r.status);
  j["t_end"] = JsonNumber(r.t_end);
  j["mode"] = NameOf(s.simulation.mode, SimulationSettings::kModeNames);
  j["steps"] = r.steps;
  if (r.status != SimulationResult::Status::kOk) j["message"] = r.message;
  j["ISE"] = ok ? JsonVector(r.ISE) : json(nullptr);
  j["ISC"] = ok ? JsonVector(r.ISC) : json(nullptr);
  j["max_abs_e1"] = ok ? JsonVector(r.max_abs_e1) : json(nullptr);
  j["tail_max_abs_e1"] = ok ? JsonVector(r.tail_max_abs_e1) : json(nullptr);
  j["tail_max_zeta_bar"] = ok ? JsonNumber(r.tail_max_zeta_bar) : json(nullptr);
  j["scenario"] = ScenarioJson(s, s.gains);
  // The settings run, by their declared field list: a valid `simulation` object.
  j["settings"] = JsonFieldWriter::Write(s.simulation);
  return j;
}

std::string SimulateText(const Scenario& s, const SimulationResult& r) {
  std::ostringstream o;
  const bool sampled = s.simulation.mode == SimulationSettings::Mode::kSampled;
  o << "adrcert simulate: " << s.source << "\n" << PlantLine(s, s.gains);
  o << "run:    " << Fmt(s.simulation.t_final) << " s, "
    << (sampled ? "sampled at " + Fmt(s.simulation.sample_rate) + " Hz (observer " +
                      (s.simulation.observer == SimulationSettings::Discretization::kZeroOrderHold
                           ? "zoh"
                           : "euler") +
                      (s.simulation.delay ? ", one-sample delay" : "") + ")"
                : "continuous (rtol " + Fmt(s.simulation.rtol) + ")")
    << ", omega = " << Fmt(s.gains.omega) << "\n\n";
  switch (r.status) {
    case SimulationResult::Status::kDiverged:
    case SimulationResult::Status::kIntegratorFailed:
      o << "status: "
        << (r.status == SimulationResult::Status::kDiverged ? "DIVERGED" : "INTEGRATOR FAILED")
        << " at t = " << Fmt(r.t_end) << " s (" << r.message << ")\n";
      return o.str();
    case SimulationResult::Status::kTimeLimit:
      o << "status: STOPPED at the time limit at t = " << Fmt(r.t_end) << " s of "
        << Fmt(s.simulation.t_final) << " s; the metrics below cover [0, " << Fmt(r.t_end)
        << "] s only\n";
      break;
    case SimulationResult::Status::kOk:
      o << "status: ok (" << r.steps << (sampled ? " samples" : " integrator steps") << ")\n";
      break;
  }
  // Units: x1's (the position unit of the scenario, e.g. rad) and v's (the command's).
  const bool tail = std::isfinite(r.tail_max_zeta_bar);
  o << "  ISE = int e1^2 dt:         " << VecText(r.ISE) << "  [x1 unit^2 * s]\n";
  o << "  ISC = int v^2 dt:          " << VecText(r.ISC) << "  [v unit^2 * s]\n";
  o << "  max |e1|:                  " << VecText(r.max_abs_e1) << "  [x1 unit]\n";
  o << "  max |e1|, last 25 %:       "
    << (tail ? VecText(r.tail_max_abs_e1) + "  [x1 unit]" : std::string("not reached")) << "\n";
  o << "  max |zeta_bar|, last 25 %: "
    << (tail ? Fmt(r.tail_max_zeta_bar) + "  [x1 unit; zeta_bar = S zeta, docs/theory.md §4]"
             : std::string("not reached"))
    << "\n";
  return o.str();
}

std::string SimulateCsvHeader(const std::vector<std::string>& columns) {
  std::string out = "t";
  for (const std::string& c : columns) out += "," + c;
  return out + "\n";
}

std::string SimulateCsvRow(double t, const std::vector<double>& row) {
  std::string out;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", t);
  out += buf;
  for (double v : row) {
    std::snprintf(buf, sizeof buf, ",%.12g", v);
    out += buf;
  }
  return out + "\n";
}

std::string SimulateCsv(const SimulationResult& r) {
  std::string out = SimulateCsvHeader(r.columns);
  for (std::size_t k = 0; k < r.rows.size(); ++k) out += SimulateCsvRow(r.times[k], r.rows[k]);
  return out;
}

}  // namespace adrcert
