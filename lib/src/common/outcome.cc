#include "adrcert/common/outcome.h"

#include "adrcert/common/fields.h"

namespace adrcert {

std::string_view ToString(Verdict v) {
  // In declaration order: kProved, kRefuted, kUndecided, kNotApplicable.
  return NameByIndex(v, {"proved", "refuted", "undecided", "not_applicable"});
}

std::string_view ToString(Termination t) {
  // In declaration order: kComplete, kTimeLimit, kIterationLimit, kSolverFailure.
  return NameByIndex(t, {"complete", "time_limit", "iteration_limit", "solver_failure"});
}

}  // namespace adrcert
