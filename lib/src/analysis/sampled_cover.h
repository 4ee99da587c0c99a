#pragma once
// Internal: the covering of the sampled loop's stable ω and period sets by cells (docs/theory.md
// §13), each proved free of eigenvalues on the unit circle (unit_circle_guardian.h) on a
// Taylor model of A_d over the cell (SampledLoopOmegaModel, SampledLoopPeriodModel), taken to
// the eigenvector coordinates of the cell's midpoint. With one point of a covered interval
// proved Schur, every point of it is. Not installed.

#include <functional>
#include <map>
#include <optional>
#include <tuple>
#include <vector>

#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/numerics/interval_search.h"
#include "numerics/multi_taylor.h"

namespace adrcert::internal {

/// A_d's Taylor model over a cell of the family's parameter.
using SampledCellModel = std::function<TaylorBox(const SampledCell&)>;

/// The real eigenvector basis V of A: [Re v, Im v] for each complex pair, unit columns, and
/// in `blocks` the sizes (1 or 2) of the diagonal blocks V⁻¹AV then nearly has. Empty when
/// the eigenvalue iteration fails.
Eigen::MatrixXd RealEigenBasis(const Eigen::MatrixXd& A, std::vector<int>& blocks);

/// A box similar to F(t) for every t of the cell: V⁻¹D⁻¹F(t)DV coefficient by coefficient,
/// D the balancing of c0's midpoint and V the real eigenvector basis of the balanced
/// midpoint (the orthogonal Schur basis when that one is too ill-conditioned to invert).
/// `blocks`, when given, receives the sizes of the diagonal blocks the box's midpoint nearly
/// has (ExcludesUnitCircle's partition).
EnclosedMatrix ModalRange(const TaylorBox& F, std::vector<int>* blocks = nullptr);

/// The same for a model in several parameters.
EnclosedMatrix ModalRange(const MultiTaylor& F, std::vector<int>* blocks = nullptr);

/// A cell of the uncertain plant (sampled_robust.h): B = diag(s)·B_ref with s_i in
/// [s_lo_i, s_hi_i] (one s for every axis when s_common: then s_lo, s_hi are constant), every
/// lag T_i in [T_lo_i, T_hi_i], 0 ≤ T_lo ≤ T_hi.
struct SampledBoxCell {
  Eigen::MatrixXd B_ref, B_model;
  Eigen::VectorXd s_lo, s_hi;
  bool s_common = true;
  Eigen::VectorXd T_lo, T_hi;
};

/// A_d as a model over the cell in its parameters t ∈ [−1, 1]^p: t_0 … t_{k−1} the scales of
/// B (k = 1 when s_common, else n), t_k … t_{k+n−1} the lags (a lag range from 0 enclosed
/// whole, by its closed form; a zero-width range a constant). Every A_d of the cell lies in
/// c0 + Σ t_j c1_j + R.
MultiTaylor SampledLoopBoxModel(const SampledBoxCell& cell, const PhysicalGains& gains,
                                DisturbanceCompensation wc, const SampledLoop& loop);

/// The pieces of the box model that no cell changes: each axis's observer map, h·1 and the
/// law's K, enclosed once for a box (the observer's exponential is the costly part of a cell).
struct SampledBoxLaw {
  std::vector<EnclosedMatrix> observer;
  EnclosedMatrix h, K;
  /// The lag axes' models met so far, by (T_lo, T_hi, parameter): cells split in another
  /// coordinate share them.
  mutable std::map<std::tuple<double, double, int>, MultiTaylor> lags;
  /// With a friction range: A_d's observer rows (the rows below the plant's), which no
  /// parameter of the box moves, enclosed at the first cell.
  mutable std::optional<EnclosedMatrix> observer_rows;
};
SampledBoxLaw SampledLoopBoxLaw(const PhysicalGains& gains, DisturbanceCompensation wc,
                                const SampledLoop& loop);

/// SampledLoopBoxModel with the law's pieces given (the gains and compensation they were
/// enclosed for).
MultiTaylor SampledLoopBoxModel(const SampledBoxCell& cell, const SampledBoxLaw& law,
                                const SampledLoop& loop);

/// The law's map from the estimate to the held input, F = B0⁻¹[−Kp −Kd −c·1] (c = 1 with
/// w_c = ẑ3), enclosed with the gains' radius (GainsRadius) and the inverse's.
/// @throws std::domain_error when B_model cannot be inverted in double precision.
EnclosedMatrix SampledLawMatrix(const Eigen::MatrixXd& B_model, const PhysicalGains& gains,
                                DisturbanceCompensation wc);

/// Whether every A_d of the cell [lo, hi] is proved free of eigenvalues on the unit circle.
bool CellExcludesUnitCircle(const SampledCellModel& model, double lo, double hi,
                            ExpPrecision precision = ExpPrecision::kQuad);

struct SampledCoverOptions {
  int max_cells = 400;  ///< per interval.
};

/// Proves the interiors of the verified intervals of `set` by covering, from each upper end
/// (the range's top for an open interval) down: a proved interval gets
/// Interval::interior = kInteriorByGuardian, with interior_from its lower end, or the lowest
/// point reached when the budget or the cells' width ran out (the part below stays
/// undecided). An interval is only touched when its upper end is proved Schur on the
/// enclosed model of that point. Returns the cells tried.
int CoverSampledSet(IntervalSet& set, const SampledCellModel& model,
                    const SampledCoverOptions& options = {});

}  // namespace adrcert::internal
