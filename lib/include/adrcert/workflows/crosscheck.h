#pragma once
/// @file crosscheck.h
/// Predicted vs simulated (`adrcert crosscheck`): the certified bounds of docs/theory.md §8 for a
/// scenario, and their comparison with a simulation of the full loop.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/analysis/bound_inputs.h"
#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/certified_bounds.h"
#include "adrcert/analysis/lyapunov_bounds.h"
#include "adrcert/analysis/peak_bound.h"
#include "adrcert/analysis/value_bound.h"
#include "adrcert/model/scenario.h"
#include "adrcert/numerics/run_control.h"
#include "adrcert/simulation/simulation.h"

namespace adrcert {

/// Searches the margin-optimal certificate (SearchCertificate), then as below. `stop` (may be
/// empty) is polled before each Newton step of the search and by the bound tuning: a cut
/// search reports its best point, verified as ever (certificate_search.h).
CertifiedBounds ComputeCertifiedBounds(const Scenario& scenario, bool tune_for_bound = true,
                                       const std::function<bool()>& stop = {});
/// The bounds for a certificate already found at the scenario's (ω, κ) (Certify passes its
/// own on; it is not searched again). `tune_for_bound` adds the bound-tuned certificate;
/// `stop` is its search's poll of a budget (TuneCertificateForBound).
CertifiedBounds ComputeCertifiedBounds(const Scenario& scenario,
                                       const OptimizedCertificate& certificate,
                                       bool tune_for_bound = true,
                                       const std::function<bool()>& stop = {});

/// The tight bound of a scenario (what `crosscheck` reports as predicted.peak_e1): for a
/// continuous loop per axis the smallest of the derivative route (docs/theory.md §8, from `inputs`),
/// the value route and, with `delta_split`, the δ-split (§12); for a sampled one its value
/// route (sampled_value_bound.h).
struct TightPeakBound {
  PeakBound peak;
  PeakBound derivative;
  ValueBoundedPeak value;
};
TightPeakBound ComputeTightPeakBound(const Scenario& scenario, const BoundInputs& inputs,
                                     bool delta_split = true);

struct CrosscheckSummary {
  CertifiedBounds lyapunov;
  /// The tight bound reported: per axis the smallest valid one of the derivative route
  /// (docs/theory.md §8, `derivative_peak`), the value route and the δ-split (§12, `value`);
  /// `peak.routes` names each axis's. For a sampled scenario: the sampled loop's value route
  /// (sampled_value_bound.h; null with measurement noise, which has no sup bound).
  PeakBound peak;
  PeakBound derivative_peak;
  ValueBoundedPeak value;
  SimulationResult simulated;
  /// Bang-bang input response of the derivative route (if asked and applicable).
  std::optional<Eigen::VectorXd> worst_case_e1;
  /// exp(α · 0.75 t_final), α the exact spectral abscissa: how much of an initial
  /// transient can remain at the start of the simulated tail (the predictions are limsup
  /// bounds; a factor near 1 means the tail is not yet the steady state).
  double transient_factor = 0.0;
  /// Whether the limsup bounds were compared with the simulated tail, and how that came out.
  enum class Soundness {
    kSound,        ///< every non-null prediction ≥ its simulated value.
    kBoundFailed,  ///< some prediction is below its simulated value.
    kNotChecked,   ///< no comparison: the run did not finish, or its tail is not yet the
                   ///< steady state the bounds describe (transient_factor > kSteadyTail).
  };
  Soundness soundness = Soundness::kNotChecked;
  bool sound = false;  ///< soundness == kSound.
  /// kTimeLimit when the budget (CrosscheckOptions::control) cut the simulation, and beyond 8
  /// axes also when it cut the certificate search or its bound tuning (their best point
  /// reported, verified) or left the worst case not run.
  Termination termination = Termination::kComplete;
  /// The budget the run had [s] (infinity: none), and whether the workflow chose it (beyond
  /// 8 axes, workflows/work_budget.h) rather than the caller.
  double budget_seconds = std::numeric_limits<double>::infinity();
  bool budget_default = false;
  std::string soundness_note;  ///< why the comparison was not made (kNotChecked).
  std::vector<std::string> warnings;  ///< NumericalWarnings of the plant and gains.
};
/// The largest transient_factor at which the simulated tail counts as steady.
inline constexpr double kSteadyTail = 1e-3;
/// "sound", "bound_failed", "not_checked".
std::string_view ToString(CrosscheckSummary::Soundness s);
struct CrosscheckOptions {
  /// Also drive the linear loop with the bang-bang input that attains the L1 bound.
  bool worst_case = false;
  /// The simulation's budget and progress (SimulationRequest::control); a run stopped at its
  /// time limit is not compared (not checked, status "time_limit"). From 9 to 16 axes the
  /// budget covers the whole run (kDefaultSecondsBeyondAxes where none is given): the
  /// certificate search and its bound tuning poll it, the simulation gets what is left.
  RunControl control;
};
/// @throws std::invalid_argument when the scenario or the control is invalid, or beyond 16
///         axes.
CrosscheckSummary Crosscheck(const Scenario& scenario, const CrosscheckOptions& options = {});

using CrosscheckResult [[deprecated("renamed CrosscheckSummary")]] = CrosscheckSummary;

}  // namespace adrcert
