#include "adrcert/workflows/work_budget.h"

#include <stdexcept>
#include <string>

namespace adrcert {

void CheckAxisBudget(const Scenario& s, int max_axes, std::string_view command) {
  if (s.n() <= max_axes) return;
  throw std::invalid_argument(
      "plant.B = a " + std::to_string(s.n()) + "x" + std::to_string(s.n()) +
      " matrix: expected at most " + std::to_string(max_axes) + " axes for " +
      std::string(command) +
      (max_axes == kMaxAxesCertificate
           ? " (the certificate search's work grows like n^6)"
           : " (the closed loop is 6n x 6n; work grows like n^3)"));
}

}  // namespace adrcert
