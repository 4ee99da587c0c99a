#pragma once
// Internal: one way to run NLopt and turn its outcome into the library's note (not installed).

#include <exception>
#include <nlopt.hpp>
#include <string>
#include <vector>

namespace adrcert::internal {

/// Runs `o` from x. NLopt leaves x and value at the best point found also when it throws
/// (round-off limited, forced stop), so the caller keeps that point either way.
inline std::string RunNlopt(nlopt::opt& o, std::vector<double>& x, double& value,
                            const char* label) {
  try {
    const nlopt::result r = o.optimize(x, value);
    return std::string(label) + (r == nlopt::MAXEVAL_REACHED   ? ": evaluation limit"
                                 : r == nlopt::MAXTIME_REACHED ? ": time limit"
                                                               : ": converged");
  } catch (const std::exception& e) {
    return std::string(label) + " stopped (" + e.what() + "); best point kept";
  }
}

}  // namespace adrcert::internal
