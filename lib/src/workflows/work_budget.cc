#include "adrcert/workflows/work_budget.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace adrcert {

void CheckAxisBudget(const Scenario& s, int max_axes, std::string_view command) {
  if (s.n() <= max_axes) return;
  throw std::invalid_argument("plant.B = a " + std::to_string(s.n()) + "x" + std::to_string(s.n()) +
                              " matrix: expected at most " + std::to_string(max_axes) +
                              " axes for " + std::string(command) +
                              (max_axes == kMaxAxesSimulation
                                   ? " (the closed loop is 6n x 6n; work grows like n^3)"
                                   : " (the certificate search's work grows like n^6)"));
}

RunControl StagedRunControl(const Scenario& s, const RunControl& control, std::string_view command,
                            bool* defaulted) {
  *defaulted = false;
  if (s.n() <= kMaxAxesCertificate) return control;
  CheckAxisBudget(s, kMaxAxesBudgeted, command);
  RunControl c = control;
  if (!std::isfinite(c.max_seconds)) {
    c.max_seconds = kDefaultSecondsBeyondAxes;
    *defaulted = true;
  }
  return c;
}

}  // namespace adrcert
