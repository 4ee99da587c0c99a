#pragma once
/// @file region.h
/// Maps over (ω, κ) and T: where the loop is stable, where the paper's certificate holds,
/// where an optimized certificate exists (docs/theory.md §3, §6, §7), the κ that maximizes the
/// certified bandwidth, and the certified ω_max as a function of T.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "adrcert/common/outcome.h"
#include "adrcert/model/scenario.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

/// A log-spaced grid lo·(hi/lo)^(k/(count−1)), k = 0 … count−1 (count = 1: just lo).
struct LogGrid {
  double lo = 1.0, hi = 1.0;
  int count = 1;
  /// Empty when valid, else a message naming `name`, its value and the constraint.
  [[nodiscard]] std::string Validate(const std::string& name) const;
  [[nodiscard]] std::vector<double> Points() const;
};

/// The largest map: ω points × κ points ≤ 2²⁰ (about 60 MB of JSON and 300 MB of memory,
/// computed or not; a grid's count alone is at most 4096).
inline constexpr double kMaxRegionPoints = 1 << 20;

struct RegionOptions {
  LogGrid omega{1e-2, 1e3, 64};
  LogGrid kappa{1e-3, 10.0, 64};
  int threads = 2;  ///< worker threads (one κ row at a time each), ≥ 1.
  /// Budget and progress: progress(rows done, rows total) after completed κ rows, from a
  /// worker thread under a lock (the library never prints; the CLI draws the line). Past
  /// max_seconds no κ row starts and rows under way stop before their next point (those
  /// points stay unset: RegionPoint::computed), the best-κ search and
  /// the T table are skipped or cut short, and the status says "time_limit". The certificate
  /// searches poll it before each Newton step. Beyond 8 axes (up to 16) a run without a
  /// budget gets kDefaultSecondsBeyondAxes (workflows/work_budget.h).
  RunControl control;
  /// κ range of the best-κ search (BestKappa), 0 < lo < hi.
  double kappa_search_lo = 1e-3, kappa_search_hi = 10.0;
  /// Per-point optimized decay margins (RegionPoint::optimized_margin, the §7 margin
  /// maximization: ~99 % of a map's time). The certified map itself comes from one SDP per
  /// κ row either way (OptimizedCertificateOmegaIntervals); false leaves the margins empty.
  bool margins = true;
  /// In sampled mode with an `uncertainty` box (no friction or compensation slopes): at every
  /// point, the verdict of the sampled loop at every fixed plant of the box
  /// (AnalyzeSampledRobustExact with 256 cells a point, docs/theory.md §10) —
  /// RegionPoint::sampled_robust. About 0.01–0.5 s a point. Off by default.
  bool sampled_robust = false;
  /// Factors of T for the ω_max-vs-T table (OmegaMaxVersusT), each > 0.
  std::vector<double> T_factors{0.01, 0.1, 1.0, 10.0, 100.0};
  /// Empty when valid, else "<field> = <value>: expected …" with the field names above
  /// (grids as "omega.lo", "kappa.count", …).
  [[nodiscard]] std::string Validate() const;
};

/// One grid point.
struct RegionPoint {
  double omega = 0.0, kappa = 0.0;
  double spectral_abscissa = 0.0;  ///< α of the closed loop (§3).
  bool exact_stable = false;
  std::optional<double> paper_lambda_min;  ///< λ_min(Q_Y1) with the scenario's weights;
                                           ///< empty when not applicable (B0 ≠ B, w_c off).
  bool paper_certified = false;
  /// The optimized decay margin max μ (§7); positive where certified (up to the solvers'
  /// accuracy at the edge of the set). Empty when not applicable, when margins were not
  /// asked (RegionOptions::margins), or when the loop is exactly unstable (then no
  /// certificate can exist, by Lyapunov's theorem, and the search is skipped).
  std::optional<double> optimized_margin;
  /// ω lies in the κ row's optimized certificate set (one SDP, its end verified: docs/theory.md §7,
  /// OptimizedCertificateOmegaIntervals), the set `bandwidth` reports.
  bool optimized_certified = false;
  /// False for the points not computed before a time limit (all else unset).
  bool computed = false;
  /// In sampled mode (simulation.mode "sampled"): ρ(A_d) of the sampled loop (docs/theory.md §10,
  /// a double-precision estimate like spectral_abscissa) and whether it is < 1.
  std::optional<double> sampled_spectral_radius;
  bool sampled_stable = false;
  /// With RegionOptions::sampled_robust: proved (Schur at every fixed plant of the box),
  /// refuted (a plant proved not Schur) or undecided, at this point.
  std::optional<Verdict> sampled_robust;
};

struct RegionMap {
  std::vector<double> omega, kappa;         ///< the grids.
  std::vector<RegionPoint> points;          ///< row-major: index = i_kappa · |omega| + i_omega.
  Termination termination = Termination::kComplete;  ///< kTimeLimit: some κ rows were not computed.
  int rows_done = 0;                        ///< κ rows computed.
};

/// Beyond 8 axes (up to 16) under a time budget, as Region.
/// @throws std::invalid_argument when the options are invalid, or beyond 16 axes.
RegionMap ComputeRegionMap(const Scenario& scenario, const RegionOptions& options);

/// The certified ω_max (sup of the optimized-certificate ω set, docs/theory.md §7) for the
/// scenario's K̄ at a given κ; empty when no ω is certified.
std::optional<double> CertifiedOmegaMax(const Scenario& scenario, double kappa);

struct KappaSearch {
  bool found = false;  ///< some κ in the range certifies some ω.
  double kappa = 0.0;  ///< the best κ found.
  double certified_omega_max = 0.0;
  double exact_omega_max = 0.0;  ///< exact ω_max at that κ (0 when unbounded/none).
  int evaluations = 0;
  std::string note;           ///< how the NLopt search stopped.
  bool time_limited = false;  ///< the budget ended the search.
};

/// Maximizes CertifiedOmegaMax over log κ ∈ [log lo, log hi]: a coarse scan (9 points)
/// then NLopt's bounded local Subplex polish from the best scan point; within
/// control.max_seconds and until control.cancel (the scan stops and the polish is cut;
/// `note` says so).
/// @throws std::invalid_argument when the range is invalid.
KappaSearch BestKappa(const Scenario& scenario, double kappa_lo, double kappa_hi,
                      const RunControl& control = {});

/// Exact and certified ω_max for T scaled by each factor (scenario's κ and K̄).
struct TScalingRow {
  double factor = 1.0;
  Eigen::VectorXd T;
  std::optional<double> exact_omega_max, certified_omega_max;
};
/// Within control.max_seconds and until control.cancel (polled inside the certificate
/// searches): a row cut short and the rows not begun are left out.
std::vector<TScalingRow> OmegaMaxVersusT(const Scenario& scenario,
                                         const std::vector<double>& factors,
                                         const RunControl& control = {});

/// What `adrcert region` reports: the map, the best-κ search and the ω_max-vs-T table.
struct RegionSummary {
  Termination termination = Termination::kComplete;  ///< kTimeLimit when any part was cut short.
  /// The budget the run had [s] (infinity: none), and whether the workflow chose it (beyond
  /// 8 axes, workflows/work_budget.h) rather than the caller.
  double budget_seconds = std::numeric_limits<double>::infinity();
  bool budget_default = false;
  RegionMap map;
  KappaSearch best_kappa;
  std::vector<TScalingRow> omega_max_vs_T;
};

/// The whole `region` workflow: ComputeRegionMap over the grids, BestKappa over
/// [kappa_search_lo, kappa_search_hi], OmegaMaxVersusT at T_factors. Up to 8 axes whole;
/// from 9 to 16 under a time budget (the caller's, else kDefaultSecondsBeyondAxes), what it
/// computed reported with termination kTimeLimit where cut.
/// @throws std::invalid_argument when the options are invalid, or beyond 16 axes.
RegionSummary Region(const Scenario& scenario, const RegionOptions& options);

using RegionReport [[deprecated("renamed RegionSummary")]] = RegionSummary;

}  // namespace adrcert
