#pragma once
// Internal: the library's one derivative-free local search, NLopt's Subplex (LN_SBPLX; Rowan,
// "Functional stability analysis of numerical algorithms", 1990), with its options in one
// struct and its outcome as the library's note. Used where an objective is cheap, smooth
// enough and of a few variables: the certificate search's cold start (two block weights),
// the bound-tuned certificate (the Cholesky factors of P̄c, P̄o), `region`'s κ and `tune`'s
// (ω, κ). Its answer is a point, never a proof: every caller re-verifies what it reports.
// Not installed.

#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace adrcert::internal {

struct SubplexOptions {
  bool maximize = false;             ///< maximize f instead of minimizing it.
  std::vector<double> lower, upper;  ///< bounds per variable; empty = unbounded.
  std::vector<double> initial_step;  ///< per variable; empty = NLopt's heuristic.
  int max_evaluations = 0;           ///< 0 = no limit.
  double xtol_rel = 0.0;             ///< NLopt's relative step tolerance (0 = unused).
  double xtol_abs = 0.0;             ///< the absolute one, every variable (0 = unused).
  /// Wall-clock budget in seconds (infinity = none; NLopt's maxtime, at least 1e-3).
  double max_seconds = std::numeric_limits<double>::infinity();
  /// Polled before every evaluation: once it returns true the search stops after that
  /// evaluation (NLopt's force_stop), keeping the best point found. May be empty.
  std::function<bool()> stop;
};

/// Runs Subplex on f from x, which holds the best point found on return (also when NLopt
/// stops early or throws: round-off limited, forced stop), and `value` f there. Returns the
/// note "NLopt Subplex: converged" / ": evaluation limit" / ": time limit", or
/// "NLopt Subplex stopped (<why>); best point kept".
std::string Subplex(const std::function<double(std::span<const double>)>& f, std::vector<double>& x,
                    double& value, const SubplexOptions& options);

}  // namespace adrcert::internal
