#pragma once
/// @file sampled_robust_certificate.h
/// One quadratic V(ξ) = ξᵀPξ for the sampled loop (sampled_loop.h) on every plant of a robust
/// box (robust_loop.h), the plant free to change at every sample: V(ξ_{k+1}) ≤ (1 − margin)
/// V(ξ_k) for every A_d(θ_k), θ_k anywhere in the box (docs/theory.md §10, "The uncertain
/// sampled loop"). A_d is not affine in θ, so the vertices' decrease alone proves nothing;
/// here the box is covered by cells, each carrying a first-order model of A_d with a
/// rigorous remainder (internal SampledLoopBoxModel), and P is proved on every cell: on the
/// model's one box, or on the boxes around the model's linear part at the cell's corners
/// (P − AᵀPA is concave in A, so its least eigenvalue over the convex hull is taken at
/// those boxes). The candidates for P: the Stein solution at the box's centre, then the SDP's
/// P of largest margin at the box's centre, corners and every point where a candidate failed
/// (cutting planes), and, once one is proved, a P for a faster decay (docs/theory.md §10).

#include <Eigen/Core>
#include <string>
#include <string_view>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/common/outcome.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

struct SampledRobustCertificateOptions {
  int max_cells = 1024;  ///< cells the covering may check, ≥ 1 (per axis for independent axes).
  /// Once a P is proved, look for one of faster decay (false: the first proved P, as the ω
  /// scan needs only existence).
  bool maximize_decay = true;
  RunControl control;    ///< polled between cells (max_seconds, cancel).
  /// Empty when valid, else "<field> = <value>: expected …".
  [[nodiscard]] std::string Validate() const;
};

/// Why a box with friction or compensation slopes has no certificate (not_applicable).
inline constexpr std::string_view kSampledRobustSlopesCertificateNote =
    "the switched sampled model holds one plant over a sample; a friction or compensation "
    "slope follows the state within a sample, which it does not cover";

/// The argument behind a certified box, reported as `decided_by`.
inline constexpr std::string_view kSampledCommonSteinMethod = "common_stein_covering";

struct SampledRobustCertificate {
  /// kProved: P is proved on every cell (certified); kUndecided: not certified (status);
  /// kNotApplicable: friction or compensation slopes (note). Never kRefuted: a failed
  /// certificate says nothing about stability.
  Outcome outcome;
  /// "certified", "not_applicable", "centre_not_certified" (no Stein P at the box's centre),
  /// "not_common" (every candidate P fails at a point of the box, fail_s/fail_T: the last
  /// one), "cell_budget", "time_limit".
  std::string status;
  [[nodiscard]] bool certified() const { return outcome.proved(); }
  Eigen::MatrixXd P;                ///< V = ξᵀPξ in the loop's coordinates (empty when none).
  double decay_per_sample = 1.0;    ///< ρ_V = √(1 − margin) < 1 when certified.
  double margin = 0.0;              ///< proved: V(k+1) ≤ (1 − margin) V(k) on every cell.
  int cells = 0;                    ///< cells on which P was proved.
  int evaluations = 0;              ///< cell checks made.
  double uncovered_share = 1.0;     ///< share of the box (unit cube) where P is not proved.
  Eigen::VectorXd fail_s, fail_T;   ///< with "not_common": the point where P fails.
  std::string note;
};

/// The certificate for `box` at `gains` (the box's B_model and w_c are the law's) and `loop`.
/// @throws std::invalid_argument on an invalid box, gains, loop or options.
SampledRobustCertificate CertifySampledRobust(const RobustBox& box, const PhysicalGains& gains,
                                              const SampledLoop& loop,
                                              const SampledRobustCertificateOptions& options = {});

/// The ω (for the gains' K̄ and κ; gains.omega ignored) where CertifySampledRobust finds a V
/// (maximize_decay off: existence is asked) inside `within` (the box's sampled robust exact
/// set, a superset): a log scan at scan.points_per_decade inside within's intervals, each
/// change bisected to scan.relative_tolerance (FindIntervalsWithin). The reported ends are
/// certified points; a point outside them is one where no V was found, which proves nothing,
/// so no end is `verified`, and the points between are scanned (Interval::interior empty).
/// An undecided point counts as not certified. Not applicable (an empty set) with slopes.
IntervalSet SampledRobustCertifiedOmegaIntervals(
    const RobustBox& box, const ScaledGains& gains, const SampledLoop& loop,
    const IntervalSet& within, const LogScanOptions& scan,
    const SampledRobustCertificateOptions& options = {});

}  // namespace adrcert
