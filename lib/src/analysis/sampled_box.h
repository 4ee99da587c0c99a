#pragma once
// Internal: the uncertain plant's box as the sampled robust analyses cover it
// (sampled_robust.h, sampled_robust_certificate.h; docs/theory.md §10, "The uncertain sampled
// loop"): its parameters θ = [s (1 or n); T (n); δ (n, with a friction range)], cells of them,
// A_d enclosed over a cell and its first-order model there (SampledLoopBoxModel, or the whole
// plant's model with friction), the rule that splits a cell, and the ω scan inside a set.
// Not installed.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "adrcert/analysis/robust_loop.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/model/gains.h"
#include "adrcert/numerics/enclosure.h"
#include "adrcert/numerics/interval_search.h"
#include "analysis/sampled_cover.h"
#include "numerics/multi_taylor.h"

namespace adrcert::internal {

/// A cell of the box's parameters θ = [s (1 or n); T (n); δ (n, with a friction range)]:
/// lo ≤ θ ≤ hi.
struct ParameterCell {
  Eigen::VectorXd lo, hi;
};

/// Whether the box has a plant friction slope range (friction_lo, friction_hi not all 0).
bool HasFrictionRange(const RobustBox& box);

/// The box, the law's gains and the sampling.
struct SampledBoxProblem {
  const RobustBox& box;
  const PhysicalGains& gains;
  const SampledLoop& loop;
  int n;
  /// The cells' common pieces (CellModel encloses them at its first call).
  mutable std::optional<SampledBoxLaw> law;
  [[nodiscard]] int scale_count() const { return box.s_common ? 1 : n; }
  /// The per-axis scales of θ.
  [[nodiscard]] Eigen::VectorXd S(const Eigen::VectorXd& theta) const {
    return scale_count() == 1 ? Eigen::VectorXd::Constant(n, theta[0])
                              : Eigen::VectorXd(theta.head(n));
  }
  /// The lags of θ.
  [[nodiscard]] Eigen::VectorXd T(const Eigen::VectorXd& theta) const {
    return theta.segment(scale_count(), n);
  }
  /// n when the box has a friction slope range (θ then ends with the slopes δ), else 0.
  [[nodiscard]] int friction_count() const { return HasFrictionRange(box) ? n : 0; }
  /// The friction slopes of θ (zeros without a range).
  [[nodiscard]] Eigen::VectorXd Friction(const Eigen::VectorXd& theta) const {
    return friction_count() ? Eigen::VectorXd(theta.tail(n)) : Eigen::VectorXd::Zero(n);
  }
};

/// Why a box with compensation slopes is not applicable to the verdict.
inline constexpr std::string_view kNoCompensationSlopesNote =
    "the sampled loop does not model the compensation's slopes (h_u \"estimate\")";
/// Why a friction range with a lag range from 0 is not applicable to the verdict.
inline constexpr std::string_view kNoFrictionFromZeroLagNote =
    "a friction slope with a lag range from 0 is not modelled in the sampled loop (its plant "
    "map needs lags > 0)";

/// Empty when max_cells ≥ 1, else "max_cells = <v>: expected >= 1" (the options' check).
std::string CellBudgetError(int max_cells);

/// The whole box as one cell, its sizes and ranges checked.
/// @throws std::invalid_argument on a box of the wrong sizes or a range not 0 ≤ lo ≤ hi < ∞.
ParameterCell WholeCell(const SampledBoxProblem& P);

/// The cell's share of the box (its parameters' unit cube; `width` the box's hi − lo).
double Share(const ParameterCell& c, const Eigen::VectorXd& width);

/// The cell split in two where its model moves most: with `model` (the cell's, in any fixed
/// coordinates) and no lag range from 0, along the parameter of the largest first-order term
/// ‖c1_j‖; else a scale by its relative width, a lag by the width of h/T over the cell (the
/// exponent of its map), a lag range from 0 by 16·T_hi/h (its closed form is linear in T
/// only below h/16). A lag range away from 0 is split at its geometric mean: the models are
/// in 1/T. Empty when the cell is a point the enclosure cannot resolve.
std::optional<std::pair<ParameterCell, ParameterCell>> Split(const SampledBoxProblem& P,
                                                             const ParameterCell& c,
                                                             const Eigen::VectorXd& width,
                                                             const MultiTaylor* model = nullptr);

/// A_d over the cell: B = diag(s)·B_ref for every s of the cell (midpoint and radius, with
/// the product's rounding), every lag of the cell and every friction slope of it
/// (sampled_loop.h's range). A point cell
/// (lo = hi) is that plant's A_d, enclosed; a lag of 0 its limit.
EnclosedMatrix CellMatrix(const SampledBoxProblem& P, const ParameterCell& c);

/// A_d's first-order model over the cell: SampledLoopBoxModel, or with a friction range the
/// whole plant's Van Loan model (lags > 0; the cell's coordinates s, τ = 1/T and δ).
MultiTaylor CellModel(const SampledBoxProblem& P, const ParameterCell& c);

/// The ω where `verdict` is proved, searched inside `within`'s intervals over within's own
/// range (FindIntervalsWithin: a log scan, each change bisected; each verdict computed once),
/// an interval from the start of one of within's that starts at its range start flagged so.
/// With `bracket`, every end is then bracketed between a proved and a refuted point
/// (VerifyIntervals); without, the ends are the scan's bisected proved points.
IntervalSet OmegaSetWithin(const IntervalSet& within, const LogScanOptions& scan, bool bracket,
                           const std::function<Verdict(double)>& verdict);

}  // namespace adrcert::internal
