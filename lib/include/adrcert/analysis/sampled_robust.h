#pragma once
/// @file sampled_robust.h
/// The sampled loop (sampled_loop.h, docs/theory.md §10) for every fixed plant of a robust
/// box (robust_loop.h: B = diag(s)·B_ref with s in its range, every lag T_i in [T_lo, T_hi],
/// T_lo ≥ 0): is A_d Schur at every point? Proved by a covering of the box (docs/theory.md
/// §10, "The uncertain sampled loop"): on each cell A_d is a first-order model in the cell's
/// parameters (internal SampledLoopBoxModel), whose box in the eigenvector coordinates of the
/// cell's midpoint is proved free of eigenvalues on the unit circle; with the box's centre
/// proved Schur, every point is. Cells not proved are split, up to a budget. Refuted only by
/// a point (the centre or a corner) proved not Schur on its enclosed A_d.

#include <Eigen/Core>
#include <string>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/common/outcome.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

struct SampledRobustOptions {
  int max_cells = 4096;  ///< cells the covering may enclose, ≥ 1.
  RunControl control;    ///< polled between cells (max_seconds, cancel).
  /// Empty when valid, else "<field> = <value>: expected …".
  [[nodiscard]] std::string Validate() const;
};

/// The name of the covering argument, reported as `decided_by`.
inline constexpr std::string_view kSampledCoveringMethod = "stein_covering";
/// The argument of a refutation: a point of the box proved not Schur.
inline constexpr std::string_view kSampledPointMethod = "point_unstable";

struct SampledRobustExact {
  /// kProved: every point of the box gives a Schur A_d (the covering left nothing);
  /// kRefuted: a point is proved not Schur (worst_*); kUndecided: uncovered_share of the
  /// box is left; kNotApplicable: the box has compensation slopes, which the sampled loop does
  /// not model, or a friction slope range with a lag range from 0 (note). A friction slope δ
  /// per axis (x2' = B u − δ x2 between samples) is a parameter of the box like s and T.
  Outcome outcome;
  Eigen::VectorXd worst_s, worst_T;  ///< the point of largest ρ(A_d) among those evaluated.
  Eigen::VectorXd worst_friction;    ///< its friction slopes (zeros without a friction range).
  double worst_spectral_radius = 0.0;  ///< ρ there (double-precision estimate).
  HurwitzVerdict::Decision worst_verdict = HurwitzVerdict::Decision::kUndecided;
  int cells = 0;                 ///< cells proved Schur.
  int evaluations = 0;           ///< enclosures built and decided (cells and points).
  double uncovered_share = 1.0;  ///< share of the box (unit cube of its parameters) left.
  int parameters = 0;            ///< coordinates with lo < hi.
  std::string note;              ///< why the covering stopped short, or was not run.
};

/// The verdict for `box` at `gains` (the box's B_model and w_c are the law's) and `loop`.
/// @throws std::invalid_argument on an invalid box, gains, loop or options.
SampledRobustExact AnalyzeSampledRobustExact(const RobustBox& box, const PhysicalGains& gains,
                                             const SampledLoop& loop,
                                             const SampledRobustOptions& options = {});

/// The ω (for the gains' K̄ and κ; gains.omega ignored) where the box's sampled loop is proved
/// Schur at every fixed plant (AnalyzeSampledRobustExact at ω), searched inside `within` (the
/// nominal sampled set): a log scan at scan.points_per_decade, each change bisected to
/// scan.relative_tolerance, then every end bracketed (VerifyIntervals) between a point proved
/// and one refuted (a plant proved not Schur) — an end next to undecided points only keeps
/// `verified` false, with its bracket. The ends are proved; the points between them are
/// scanned, not proved (Interval::interior empty). An undecided point counts as not stable
/// (IntervalSet::undecided). Not applicable (an empty set) with slopes (HasSlopes).
IntervalSet SampledRobustExactOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                             const SampledLoop& loop, const IntervalSet& within,
                                             const LogScanOptions& scan,
                                             const SampledRobustOptions& options = {});

/// Whether the box has friction or compensation slopes (the certificate's switched model does
/// not cover them: sampled_robust_certificate.h).
bool SampledRobustHasSlopes(const RobustBox& box);

/// Why the verdict does not apply to the box (empty: it does): compensation slopes, which the
/// sampled loop does not model, or a friction slope range with a lag range from 0.
std::string SampledRobustExactNotApplicable(const RobustBox& box);

}  // namespace adrcert
