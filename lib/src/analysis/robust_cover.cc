#include "robust_cover.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <vector>

#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/numerics/enclosure.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "robust_coordinates.h"
#include "robust_unchecked.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
struct Cell {
  VectorXd lo, hi;  // in the unit cube
  double volume;
};

enum class CellVerdict { kProved, kUnstable, kNotProved };

// The common-V searches a covering may run: an SDP a sub-box (~1 ms at n = 1, ~0.1 s at
// n = 4), far stronger than the centre's P near the box's edge (a box at 0.99 of its ω edge:
// 137 sub-boxes with it, > 1024 without): up to kMaxCertificateCells at n = 1, fewer beyond
// (a box that cannot be covered costs them all).
constexpr int kMaxCertificateCells = 256;
int CertificateCells(int max_cells, int n) {
  return std::max(8, std::min(max_cells, kMaxCertificateCells) / (n * n * n));
}
// Where a lag range reaching 0 is split, a share of T_hi (CoverRobustBox).
constexpr double kRaySplit = 0.1;

// One P for the whole cell: the Lyapunov solution of the centre's balanced matrix, P ≻ 0
// proved, and the decrease −(A_vᵀP + PA_v) ≻ 0 proved at each of the cell's vertices (in the
// centre's balanced coordinates, an exact similarity). Every point of the cell is a convex
// combination of the vertex matrices (multi-affine entries, product weights), so the
// decrease, and with P ≻ 0 Hurwitz stability, holds on the whole cell. Each vertex matrix is
// the box that holds the exact one (EnclosedRobustLoopMatrix).
CellVerdict VerifyCellByCentre(const RobustBox& box, const PhysicalGains& gains,
                               const RobustCoordinates& coords, const Cell& c) {
  const int p = coords.size();
  const MatrixXd Ac = RobustLoopMatrix(box, gains, coords.Frozen(0.5 * (c.lo + c.hi)));
  VectorXd d;
  const MatrixXd Mb = Balance(Ac, &d);
  const VectorXd dinv = d.cwiseInverse();
  const std::optional<ContinuousLyapunovSolver> solver = ContinuousLyapunovSolver::TryFactor(Mb);
  if (!solver) return CellVerdict::kNotProved;
  MatrixXd P = solver->Solve(MatrixXd::Identity(Mb.rows(), Mb.cols())).P;
  P = (0.5 * (P + P.transpose())).eval();
  if (!P.allFinite() || !VerifiedPositiveDefinite(P)) {
    const EnclosedMatrix Ae =
        EnclosedRobustLoopMatrix(box, gains, coords.Frozen(0.5 * (c.lo + c.hi)));
    return Ae.mid.size() && VerifyHurwitz(Ae).unstable() ? CellVerdict::kUnstable
                                                         : CellVerdict::kNotProved;
  }
  const long corners = 1L << p;
  for (long k = 0; k < corners; ++k) {
    VectorXd u(p);
    for (int j = 0; j < p; ++j) u[j] = (k >> j) & 1L ? c.hi[j] : c.lo[j];
    const EnclosedMatrix V = EnclosedRobustLoopMatrix(box, gains, coords.Frozen(u));
    if (V.mid.size() == 0) return CellVerdict::kNotProved;
    // In the centre's balanced coordinates: D⁻¹VD, exact (powers of 2).
    const EnclosedMatrix Vb{dinv.asDiagonal() * V.mid * d.asDiagonal(),
                            dinv.asDiagonal() * V.rad * d.asDiagonal()};
    if (!VerifiedLyapunovDecrease(P, Vb)) return CellVerdict::kNotProved;
  }
  return CellVerdict::kProved;
}

// The cell by its centre's P, else by a common V of the cell's box (SearchRobustCertificate,
// verified there: a V for time-varying parameters is one for every fixed point; with a lag
// range reaching 0 its ũ-decoupled V covers every T ≤ T_hi).
CellVerdict VerifyCell(const RobustBox& box, const PhysicalGains& gains,
                       const RobustCoordinates& coords, const Cell& c, int& certificate_budget) {
  CellVerdict v = CellVerdict::kNotProved;
  if (!box.lag_reaches_zero()) {
    v = VerifyCellByCentre(box, gains, coords, c);
    if (v != CellVerdict::kNotProved) return v;
  }
  if (certificate_budget <= 0) return v;
  --certificate_budget;
  RobustCertificateOptions o;
  o.maximize_decay = false;
  const RobustBox cell = coords.SubBox(c.lo, c.hi);
  if (internal::SearchRobustCertificateUnchecked(cell, gains, o).certified())
    return CellVerdict::kProved;
  return v;
}

}  // namespace

namespace {
RobustCover CoverBox(const RobustBox& box, const PhysicalGains& gains, int max_cells,
                     const std::function<bool()>& stop, bool decide_only);
}  // namespace

RobustCover CoverRobustBox(const RobustBox& box, const PhysicalGains& gains, int max_cells,
                           const std::function<bool()>& stop, bool decide_only) {
  if (!box.lag_reaches_zero()) return CoverBox(box, gains, max_cells, stop, decide_only);
  {  // the whole box by one ũ-decoupled V first: one SDP where it holds
    RobustCertificateOptions o;
    o.maximize_decay = false;
    if (internal::SearchRobustCertificateUnchecked(box, gains, o).certified()) {
      RobustCover whole;
      whole.covered = true;
      whole.uncovered_share = 0.0;
      whole.cells = 1;
      return whole;
    }
  }
  // A lag range reaching 0 is a ray in T⁻¹, which only a ũ-decoupled common V covers: weak
  // near the edge (a box at 0.9 of its ω edge: not covered in 1024 sub-boxes). Its short
  // part, T ≤ kRaySplit·T_hi, is left to that V, the rest to the centre's P.
  RobustBox ray = box, rest = box;
  for (Eigen::Index i = 0; i < box.T_lo.size(); ++i)
    if (box.T_lo[i] == 0.0) ray.T_hi[i] = rest.T_lo[i] = kRaySplit * box.T_hi[i];
  // The two parts' shares are of their own unit cubes: the larger one is reported.
  const RobustCover a = CoverBox(rest, gains, max_cells, stop, decide_only);
  if (decide_only && !a.covered) return a;  // the box is not covered, whatever the ray gives
  RobustCover b = CoverBox(ray, gains, std::max(1, max_cells - a.cells), stop, decide_only);
  b.cells += a.cells + 1;
  b.covered = a.covered && b.covered;
  b.uncovered_share = std::max(a.uncovered_share, b.uncovered_share);
  if (!a.covered) b.note = a.note;
  return b;
}

namespace {
RobustCover CoverBox(const RobustBox& box, const PhysicalGains& gains, int max_cells,
                     const std::function<bool()>& stop, bool decide_only) {
  RobustCover out;
  const RobustCoordinates coords(box, RobustCoordinates::Mode::kVertices);
  const int p = coords.size();
  // The largest sub-boxes get the common-V searches first (the queue is breadth first: the
  // box, its halves, its quarters).
  int certificate_budget = CertificateCells(max_cells, box.n());
  std::deque<Cell> queue{{VectorXd::Zero(p), VectorXd::Ones(p), 1.0}};  // breadth first
  double uncovered = 0.0;
  while (!queue.empty()) {
    // Each queued sub-box needs a verification at least: beyond the budget left, the
    // covering cannot succeed.
    if (decide_only &&
        (static_cast<long>(queue.size()) > max_cells - out.cells || uncovered > 0.0)) {
      for (const Cell& c : queue) uncovered += c.volume;
      break;
    }
    Cell c = queue.front();
    queue.pop_front();
    if (out.cells >= max_cells) {
      uncovered += c.volume;
      continue;
    }
    if (stop && stop()) {
      uncovered += c.volume;
      if (out.note.empty()) out.note = "stopped at the time limit";
      continue;
    }
    ++out.cells;
    const CellVerdict v = VerifyCell(box, gains, coords, c, certificate_budget);
    if (v == CellVerdict::kProved) continue;
    // Split the widest coordinate, unless the cell is already at the resolution limit.
    int k = 0;
    for (int j = 1; j < p; ++j)
      if (c.hi[j] - c.lo[j] > c.hi[k] - c.lo[k]) k = j;
    if (p == 0 || c.hi[k] - c.lo[k] < std::ldexp(1.0, -24) || v == CellVerdict::kUnstable) {
      uncovered += c.volume;
      if (out.note.empty())
        out.note = v == CellVerdict::kUnstable
                       ? "a sub-box's centre is proved unstable"
                       : "a sub-box could not be decided at the resolution limit";
      continue;
    }
    const double m = coords.SplitPoint(k, c.lo[k], c.hi[k]);
    Cell a = c, b = c;
    a.hi[k] = m;
    b.lo[k] = m;
    a.volume = c.volume * (m - c.lo[k]) / (c.hi[k] - c.lo[k]);
    b.volume = c.volume - a.volume;
    queue.push_back(a);
    queue.push_back(b);
  }
  out.uncovered_share = uncovered;
  out.covered = uncovered == 0.0;
  if (!out.covered && out.note.empty())
    out.note = "the budget of " + std::to_string(max_cells) + " sub-boxes ran out";
  return out;
}
}  // namespace

}  // namespace adrcert::internal
