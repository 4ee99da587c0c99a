#include "adrcert/analysis/sampled_robust.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <vector>

#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/unit_circle_guardian.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"
#include "sampled_cover.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string SampledRobustOptions::Validate() const {
  if (max_cells < 1) return "max_cells = " + std::to_string(max_cells) + ": expected >= 1";
  return {};
}

namespace {

// A cell of the box's parameters θ = [s (1 or n); T (n)].
struct Cell {
  VectorXd lo, hi;
};

struct Problem {
  const RobustBox& box;
  const PhysicalGains& gains;
  const SampledLoop& loop;
  int n;
  [[nodiscard]] int scale_count() const { return box.s_common ? 1 : n; }
  [[nodiscard]] VectorXd S(const VectorXd& theta) const {
    const int k = scale_count();
    return k == 1 ? VectorXd::Constant(n, theta[0]) : VectorXd(theta.head(n));
  }
  [[nodiscard]] VectorXd T(const VectorXd& theta) const { return theta.tail(n); }
};

// A_d over the cell: B = diag(s)·B_ref for every s of the cell (midpoint and radius, with the
// product's rounding), every lag of the cell (sampled_loop.h's range).
EnclosedMatrix CellMatrix(const Problem& P, const Cell& c) {
  const VectorXd s_lo = P.S(c.lo), s_hi = P.S(c.hi);
  const VectorXd s_mid = 0.5 * (s_lo + s_hi);
  const VectorXd s_rad =
      (0.5 * (s_hi - s_lo) + RoundingGamma(1.0) * s_mid.cwiseAbs()) * kRadiusInflation;
  Plant plant;
  plant.B = s_mid.asDiagonal() * P.box.B_ref;
  plant.B_model = P.box.B_model;
  plant.T = 0.5 * (P.T(c.lo) + P.T(c.hi));
  // T must be positive for the plant's checks; a lag range from 0 is enclosed in closed form.
  for (int i = 0; i < P.n; ++i)
    if (!(plant.T[i] > 0.0)) plant.T[i] = std::max(P.T(c.hi)[i], 1e-300);
  SampledLoopRange range;
  range.T_lo = P.T(c.lo);
  range.T_hi = P.T(c.hi);
  range.B_rad = (s_rad.asDiagonal() * P.box.B_ref.cwiseAbs()) +
                RoundingGamma(1.0) * plant.B.cwiseAbs();
  return EnclosedSampledLoopMatrix(plant, P.gains, P.box.w_c, P.loop, range);
}

// Whether every A_d of the cell is proved free of eigenvalues on the unit circle: the cell's
// model (SampledLoopBoxModel) in the eigenvector coordinates of its midpoint, one box, and
// the guardian's exclusion (unit_circle_guardian.h).
bool CellExcludesUnitCircle(const Problem& P, const Cell& c) {
  internal::SampledBoxCell cell{P.box.B_ref, P.box.B_model, P.S(c.lo), P.S(c.hi),
                                P.box.s_common, P.T(c.lo), P.T(c.hi)};
  try {
    std::vector<int> blocks;
    const EnclosedMatrix box =
        internal::ModalRange(internal::SampledLoopBoxModel(cell, P.gains, P.box.w_c, P.loop), &blocks);
    return ExcludesUnitCircle(box, blocks);
  } catch (const std::overflow_error&) {
    return false;  // a cell too wide for the exponential's bound
  }
}

}  // namespace

SampledRobustExact AnalyzeSampledRobustExact(const RobustBox& box, const PhysicalGains& gains,
                                             const SampledLoop& loop,
                                             const SampledRobustOptions& options) {
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  const int n = box.n();
  internal::CheckVectorSize(box.T_lo, n, "box.T_lo");
  internal::CheckVectorSize(box.T_hi, n, "box.T_hi");
  internal::CheckVectorSize(box.s_lo, n, "box.s_lo");
  internal::CheckVectorSize(box.s_hi, n, "box.s_hi");
  SampledRobustExact out;
  const auto nonzero = [](const VectorXd& lo, const VectorXd& hi) {
    return lo.size() != 0 && ((lo.array() != 0.0).any() || (hi.array() != 0.0).any());
  };
  if (nonzero(box.friction_lo, box.friction_hi) ||
      nonzero(box.compensation_lo, box.compensation_hi)) {
    out.outcome.verdict = Verdict::kNotApplicable;
    out.note = "the sampled loop does not model friction or compensation slopes";
    out.outcome.message = out.note;
    return out;
  }
  const Problem P{box, gains, loop, n};
  const int k = P.scale_count();
  Cell whole{VectorXd(k + n), VectorXd(k + n)};
  whole.lo.head(k) = box.s_lo.head(k);
  whole.hi.head(k) = box.s_hi.head(k);
  whole.lo.tail(n) = box.T_lo;
  whole.hi.tail(n) = box.T_hi;
  for (int j = 0; j < k + n; ++j)
    if (!(whole.lo[j] <= whole.hi[j]) || !(whole.lo[j] >= 0.0) || !std::isfinite(whole.hi[j]))
      internal::Fail("box", internal::Num(whole.lo[j]) + " .. " + internal::Num(whole.hi[j]),
                     "ranges 0 <= lo <= hi, finite");
  const VectorXd width = whole.hi - whole.lo;
  out.parameters = static_cast<int>((width.array() > 0.0).count());
  const Deadline deadline(options.control);

  // Points first: the centre and the corners (at most 64), each proved on its own enclosed
  // A_d; one proved unstable refutes the box.
  std::vector<VectorXd> points{0.5 * (whole.lo + whole.hi)};
  const int free = out.parameters;
  if (free <= 6) {
    std::vector<int> idx;
    for (int j = 0; j < k + n; ++j)
      if (width[j] > 0.0) idx.push_back(j);
    for (int mask = 0; mask < (1 << free); ++mask) {
      VectorXd p = whole.lo;
      for (int b = 0; b < free; ++b)
        if (mask & (1 << b)) p[idx[b]] = whole.hi[idx[b]];
      points.push_back(p);
    }
  }
  HurwitzVerdict::Decision centre = HurwitzVerdict::Decision::kUndecided;  // points[0]'s
  for (const VectorXd& p : points) {
    // A lag of 0 has no sampled map of its own: the point is its limit, enclosed with the
    // lag range [0, 0].
    const EnclosedMatrix Ad = CellMatrix(P, Cell{p, p});
    ++out.evaluations;
    const double rho = Eigenvalues(Ad.mid).cwiseAbs().maxCoeff();
    const HurwitzVerdict::Decision d = VerifySchur(Ad).decision;
    if (&p == &points.front()) centre = d;
    if (out.worst_s.size() == 0 || rho > out.worst_spectral_radius ||
        d == HurwitzVerdict::Decision::kUnstable) {
      out.worst_spectral_radius = rho;
      out.worst_s = P.S(p);
      out.worst_T = P.T(p);
      out.worst_verdict = d;
    }
    if (d == HurwitzVerdict::Decision::kUnstable) {
      out.outcome = {Verdict::kRefuted, Termination::kComplete, std::string(kSampledPointMethod),
                     "a point of the box is proved not Schur"};
      return out;
    }
  }

  // The covering: the box is connected and its centre is proved Schur, so where no cell
  // has an eigenvalue on the unit circle every point is Schur (docs/theory.md §13). A cell
  // not proved is split at its widest coordinate (relative to the box), within the budget.
  if (centre != HurwitzVerdict::Decision::kStable) {
    out.outcome.verdict = Verdict::kUndecided;
    out.note = "the box's centre is not proved Schur";
    out.outcome.message = out.note;
    return out;
  }
  std::deque<Cell> todo{whole};
  double covered = 0.0;
  const auto share = [&](const Cell& c) {
    double v = 1.0;
    for (int j = 0; j < k + n; ++j)
      if (width[j] > 0.0) v *= (c.hi[j] - c.lo[j]) / width[j];
    return v;
  };
  bool stopped = false;
  while (!todo.empty()) {
    if (deadline.Passed()) {
      stopped = true;
      break;
    }
    if (out.evaluations >= options.max_cells + static_cast<int>(points.size())) break;
    const Cell c = todo.front();
    todo.pop_front();
    ++out.evaluations;
    if (CellExcludesUnitCircle(P, c)) {
      ++out.cells;
      covered += share(c);
      continue;
    }
    // Split where the cell's model moves most: a scale by its relative width, a lag by the
    // width of h/T over the cell (the exponent of its map), a lag range from 0 by 16·T_hi/h
    // (its closed form is linear in T only below h/16).
    int split = -1;
    double best = 0.0;
    for (int j = 0; j < k + n; ++j) {
      if (!(c.hi[j] > c.lo[j])) continue;
      const double m = j < k ? (c.hi[j] - c.lo[j]) / (c.hi[j] + c.lo[j])
                       : c.lo[j] > 0.0 ? 0.5 * loop.period * (1.0 / c.lo[j] - 1.0 / c.hi[j])
                                       : 16.0 * c.hi[j] / loop.period;
      if (m > best) {
        best = m;
        split = j;
      }
    }
    if (split < 0 || (c.hi[split] - c.lo[split]) < 1e-12 * width[split]) {
      // a point the enclosure cannot decide
      todo.push_back(c);
      break;
    }
    Cell a = c, b = c;
    // A lag range away from 0 is split at its geometric mean: the models are in 1/T.
    const double mid = split >= k && c.lo[split] > 0.0 ? std::sqrt(c.lo[split] * c.hi[split])
                                                       : 0.5 * (c.lo[split] + c.hi[split]);
    a.hi[split] = mid;
    b.lo[split] = mid;
    todo.push_back(a);
    todo.push_back(b);
  }
  out.uncovered_share = todo.empty() ? 0.0 : std::max(0.0, 1.0 - covered);
  if (todo.empty()) {
    out.outcome = {Verdict::kProved, Termination::kComplete, std::string(kSampledCoveringMethod),
                   ""};
  } else {
    out.outcome.verdict = Verdict::kUndecided;
    out.outcome.termination = stopped ? Termination::kTimeLimit : Termination::kIterationLimit;
    out.note = stopped ? "the time limit stopped the covering"
                       : "the covering reached its cell budget (" +
                             std::to_string(options.max_cells) + " cells)";
    out.outcome.message = out.note;
  }
  return out;
}

}  // namespace adrcert
