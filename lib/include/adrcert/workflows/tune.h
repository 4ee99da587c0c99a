#pragma once
/// @file tune.h
/// `adrcert tune`: the certified (ω, κ) that minimizes a bound on the tracking error
/// (docs/theory.md §8).

#include <limits>
#include <string>
#include <string_view>

#include "adrcert/model/scenario.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

/// `tune`: minimize the chosen certified e1 bound over (ω, κ) subject to a certificate
/// existing (docs/theory.md §7), by NLopt Subplex over log ω ∈ [ω0/30, 30ω0], log κ ∈ [0.01, 3]
/// from the best point of a 7×4 grid (ω0 the scenario's ω).
enum class TuneObjective {
  kTight,     ///< crosscheck's tight bound (ComputeTightPeakBound, without the δ-split).
  kLyapunov,  ///< the sound Lyapunov bound on limsup |e1| (lyapunov_bounds.h).
};
/// "tight" / "lyapunov".
std::string_view ToString(TuneObjective objective);
struct TuneSummary {
  bool found = false;
  double omega = 0.0, kappa = 0.0;
  double bound = 0.0;        ///< max over axes of the chosen e1 bound at the optimum.
  double start_bound = 0.0;  ///< the same at the scenario's own (ω, κ) (0 if none).
  int evaluations = 0;
  std::string note;
  Termination termination = Termination::kComplete;  ///< kTimeLimit: the best point found in time.
  /// The budget the run had [s] (infinity: none), and whether the workflow chose it (beyond
  /// 8 axes, workflows/work_budget.h) rather than the caller.
  double budget_seconds = std::numeric_limits<double>::infinity();
  bool budget_default = false;
};
struct TuneOptions {
  TuneObjective objective = TuneObjective::kTight;
  /// Budget and progress (progress in evaluations of about 90). The certificate searches of
  /// each evaluation poll it before each Newton step (a cut evaluation counts as not
  /// certified); the bounds of an evaluation run to their end.
  RunControl control;
};
/// Up to 8 axes whole; from 9 to 16 under a time budget (the caller's, else
/// kDefaultSecondsBeyondAxes of workflows/work_budget.h), the best point found within it.
/// @throws std::invalid_argument when the scenario or the control is invalid, or beyond 16
///         axes.
TuneSummary Tune(const Scenario& scenario, const TuneOptions& options = {});

using TuneResult [[deprecated("renamed TuneSummary")]] = TuneSummary;

}  // namespace adrcert
