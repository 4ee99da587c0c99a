#include "sdp.h"

#include "adrcert/common/fields.h"

namespace adrcert::internal {

std::string_view ToString(SdpTermination t) {
  // In declaration order: kConverged, kStopped, kFeasiblePoint, kIterationLimit, kInfeasible,
  // kSolverFailure, kNotAvailable, kCancelled.
  return NameByIndex(t, {"converged", "stopped", "feasible_point", "iteration_limit", "infeasible",
                         "solver_failure", "not_available", "cancelled"});
}

}  // namespace adrcert::internal
