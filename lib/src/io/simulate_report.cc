#include <cmath>
#include <cstdio>
#include <sstream>

#include "report_common.h"

namespace adrcert {

using namespace internal;  // the shared report helpers (report_common.h)

std::string SimulateJson(const Scenario& s, const SimulationResult& r) {
  json j;
  const bool ok = r.status == SimulationResult::Status::kOk;
  j["status"] = ToString(r.status);
  j["t_end"] = JsonNumber(r.t_end);
  j["mode"] = NameOf(s.simulation.mode, SimulationSettings::kModeNames);
  j["steps"] = r.steps;
  if (!ok) j["message"] = r.message;
  j["ISE"] = ok ? JsonVector(r.ISE) : json(nullptr);
  j["ISC"] = ok ? JsonVector(r.ISC) : json(nullptr);
  j["max_abs_e1"] = ok ? JsonVector(r.max_abs_e1) : json(nullptr);
  j["tail_max_abs_e1"] = ok ? JsonVector(r.tail_max_abs_e1) : json(nullptr);
  j["tail_max_zeta_bar"] = ok ? JsonNumber(r.tail_max_zeta_bar) : json(nullptr);
  j["scenario"] = ScenarioJson(s, s.gains);
  // The settings run, by their declared field list: a valid `simulation` object.
  j["settings"] = JsonFieldWriter::Write(s.simulation);
  return j.dump(2);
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
  if (r.status != SimulationResult::Status::kOk) {
    o << "status: "
      << (r.status == SimulationResult::Status::kDiverged ? "DIVERGED" : "INTEGRATOR FAILED")
      << " at t = " << Fmt(r.t_end) << " s (" << r.message << ")\n";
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

}  // namespace adrcert
