#pragma once
/// @file bandwidth.h
/// `adrcert bandwidth`: the observer bandwidths ω that are exactly stable, and those the
/// paper's and the optimized certificates cover, for the scenario's κ.

#include <optional>
#include <string>
#include <vector>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/model/scenario.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

struct BandwidthOptions {
  LogScanOptions scan;          ///< ω range and tolerances (defaults 1e-4 … 1e6).
  std::optional<double> kappa;  ///< overrides the scenario's κ (K̄ kept).
  /// Scan density for the optimized-certificate set (searched only inside the exact set;
  /// each point is a convex search, so the default is coarser than `scan`); its ends are
  /// bisected to max(scan.relative_tolerance, 1e-8).
  int optimized_points_per_decade = 10;
  /// Relative tolerance of the sampled robust set's ends (each point a covering).
  double sampled_robust_tolerance = 2e-3;
  CertificateSearchOptions search;
  /// Budget, progress (stages done of the total) and cancel, checked between the stages —
  /// the exact set (always computed), the sampled set, the certificates' sets, the robust
  /// exact set, the robust certified set, the constant-T set, the sampled robust set — so a
  /// stage in progress runs to its end (the sampled robust coverings also poll it).
  RunControl control;
  /// Empty when valid, else a message naming the field.
  [[nodiscard]] std::string Validate() const;
};

struct BandwidthSummary {
  double kappa = 0.0;
  Eigen::VectorXd T;      ///< the plant's T (for ω_max·T).
  IntervalSet exact;      ///< ω with a stable loop (§3).
  IntervalSet paper;      ///< ω where Q_Y1 ≻ 0 with the scenario's weights (§6).
  IntervalSet optimized;  ///< ω where an optimized block-diagonal certificate exists (§7).
  bool certificate_applicable = true;  ///< false when B0 ≠ B or w_c is off.
  /// When simulation.mode is "sampled": the ω where the sampled loop (§10) is stable, at
  /// the scenario's period, observer and delay (same scan options as `exact`).
  std::optional<IntervalSet> sampled;
  std::optional<SampledLoop> sampled_loop;
  /// docs/theory.md §11 over RobustBoxOf(scenario): ω stable for every fixed point of the box, and
  /// ω with one quadratic V for the whole box (inside robust_exact: one SDP and the
  /// existence test where RobustOneSdpApplies, else a scan at optimized_points_per_decade;
  /// ends to max(scan tolerance, 1e-6)).
  IntervalSet robust_exact, robust_certified;
  /// ω with a V = ξᵀ(P0 + P1/T)ξ (time-invariant lag; only when 0 < T_lo < T_hi on every
  /// axis and the axes are decoupled or n = 1: robust_parameter_dependent_applicable).
  IntervalSet robust_parameter_dependent;
  bool robust_parameter_dependent_applicable = false;
  /// Sampled mode with an `uncertainty` box (docs/theory.md §10, "The uncertain sampled
  /// loop"): the ω where the sampled loop is proved Schur at every fixed plant of the box
  /// (inside `sampled`). Ends proved, to sampled_robust_tolerance; the points between them
  /// scanned at optimized_points_per_decade. Empty otherwise, with the reason.
  std::optional<IntervalSet> sampled_robust_exact;
  /// The same mode and box: the ω (inside sampled_robust_exact) where one V is certified for
  /// the plant switching inside the box at every sample (SampledRobustCertifiedOmegaIntervals:
  /// ends certified, bisected to sampled_robust_tolerance; the points between scanned).
  std::optional<IntervalSet> sampled_robust_certified;
  std::string sampled_robust_note;            ///< why the sampled robust sets were not searched.
  std::string sampled_robust_certified_note;  ///< why the certified one was not (slopes).

  bool robust_from_uncertainty = false;
  /// robust_exact read off `exact` by the ωT scaling (RobustExactFromNominal: the default
  /// box T ∈ [0, T] of n = 1 or decoupled axes) rather than searched.
  bool robust_exact_by_scaling = false;
  std::vector<std::string> warnings;  ///< NumericalWarnings of the plant and gains.
  /// kTimeLimit and the stages left out ("sampled", "paper_certificate",
  /// "optimized_certificate", "robust.exact", "robust.certified",
  /// "robust.parameter_dependent", "sampled.robust.exact") when the budget ran out: their sets are empty and not
  /// answers (the reports print them as not computed).
  Completion completion;
};

/// @throws std::invalid_argument when the options are invalid.
BandwidthSummary Bandwidth(const Scenario& scenario, const BandwidthOptions& options = {});

using BandwidthResult [[deprecated("renamed BandwidthSummary")]] = BandwidthSummary;

}  // namespace adrcert
