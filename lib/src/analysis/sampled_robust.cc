#include "adrcert/analysis/sampled_robust.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/unit_circle_guardian.h"
#include "adrcert/numerics/verified.h"
#include "sampled_box.h"
#include "sampled_cover.h"

namespace adrcert {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string SampledRobustOptions::Validate() const { return internal::CellBudgetError(max_cells); }

namespace {

using Problem = internal::SampledBoxProblem;
using Cell = internal::ParameterCell;
using internal::CellMatrix;
using internal::CellModel;
using internal::Share;
using internal::Split;
using internal::WholeCell;

// Whether every A_d of the cell is proved free of eigenvalues on the unit circle: the cell's
// model (SampledLoopBoxModel) in the eigenvector coordinates of its midpoint, one box, and
// the guardian's exclusion (unit_circle_guardian.h).
bool CellExcludesUnitCircle(const Problem& P, const Cell& c) {
  try {
    std::vector<int> blocks;
    const EnclosedMatrix box = internal::ModalRange(CellModel(P, c), &blocks);
    return ExcludesUnitCircle(box, blocks);
  } catch (const std::overflow_error&) {
    return false;  // a cell too wide for the exponential's bound
  }
}

}  // namespace

namespace {
// A slope range that is not all zeros.
bool NonzeroRange(const VectorXd& lo, const VectorXd& hi) {
  return lo.size() != 0 && ((lo.array() != 0.0).any() || (hi.array() != 0.0).any());
}
}  // namespace

std::string SampledRobustExactNotApplicable(const RobustBox& box) {
  if (NonzeroRange(box.compensation_lo, box.compensation_hi))
    return std::string(internal::kNoCompensationSlopesNote);
  if (internal::HasFrictionRange(box) && box.T_lo.size() != 0 && (box.T_lo.array() == 0.0).any())
    return std::string(internal::kNoFrictionFromZeroLagNote);
  return {};
}

bool SampledRobustHasSlopes(const RobustBox& box) {
  return NonzeroRange(box.friction_lo, box.friction_hi) ||
         NonzeroRange(box.compensation_lo, box.compensation_hi);
}

namespace {

// The verdict for one box, its axes taken together.
SampledRobustExact AnalyzeOne(const RobustBox& box, const PhysicalGains& gains,
                              const SampledLoop& loop, const SampledRobustOptions& options) {
  const int n = box.n();
  const Problem P{box, gains, loop, n, {}};
  const Cell whole = WholeCell(P);
  SampledRobustExact out;
  if (std::string why = SampledRobustExactNotApplicable(box); !why.empty()) {
    out.outcome.verdict = Verdict::kNotApplicable;
    out.note = std::move(why);
    out.outcome.message = out.note;
    return out;
  }
  const VectorXd width = whole.hi - whole.lo;
  out.parameters = static_cast<int>((width.array() > 0.0).count());
  const Deadline deadline(options.control);

  // Points first: the centre and the corners (at most 64), each proved on its own enclosed
  // A_d; one proved unstable refutes the box.
  std::vector<VectorXd> points{0.5 * (whole.lo + whole.hi)};
  const int free = out.parameters;
  if (free <= 6) {
    std::vector<int> idx;
    for (int j = 0; j < static_cast<int>(width.size()); ++j)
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
      out.worst_friction = P.Friction(p);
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
  if (out.parameters == 0) {  // the box is its centre, proved Schur on its enclosed A_d
    out.uncovered_share = 0.0;
    out.outcome = {Verdict::kProved, Termination::kComplete, std::string(kSampledCoveringMethod),
                   ""};
    return out;
  }
  std::deque<Cell> todo{whole};
  double covered = 0.0;
  const auto share = [&](const Cell& c) { return Share(c, width); };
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
    // The guardian on the cell's model, else the discrete inertia theorem on the cell's box
    // (one P with P − ÃᵀPÃ ≻ 0 for every matrix of it: each is Schur), which still decides
    // where ωh is small and the eigenvalues crowd 1.
    if (CellExcludesUnitCircle(P, c) ||
        VerifySchur(CellMatrix(P, c)).decision == HurwitzVerdict::Decision::kStable) {
      ++out.cells;
      covered += share(c);
      continue;
    }
    const std::optional<std::pair<Cell, Cell>> halves = Split(P, c, width);
    if (!halves) {
      // a point the enclosure cannot decide
      todo.push_back(c);
      break;
    }
    todo.push_back(halves->first);
    todo.push_back(halves->second);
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

}  // namespace

SampledRobustExact AnalyzeSampledRobustExact(const RobustBox& box, const PhysicalGains& gains,
                                             const SampledLoop& loop,
                                             const SampledRobustOptions& options) {
  if (std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  const int n = box.n();
  if (n == 1 || !box.decoupled() || !SampledRobustExactNotApplicable(box).empty())
    return AnalyzeOne(box, gains, loop, options);
  // Independent axes (B_ref and B_model diagonal): A_d(θ) is the direct sum of the axes' maps,
  // axis i's depending on its s_i (or the common s) and T_i only, so every plant of the box is
  // Schur exactly when every axis's box is proved so, and one axis's point proved not Schur
  // makes the whole loop not Schur there. The worst point: the axis of the largest ρ, the
  // others at their own worst lag (and scale, when the scales are independent).
  const Problem P{box, gains, loop, n, {}};
  const Cell whole = WholeCell(P);  // the box's sizes and ranges
  const Deadline deadline(options.control);
  SampledRobustExact out;
  out.outcome = {Verdict::kProved, Termination::kComplete, std::string(kSampledCoveringMethod), ""};
  out.uncovered_share = 0.0;
  out.parameters = static_cast<int>(((whole.hi - whole.lo).array() > 0.0).count());
  out.worst_s = 0.5 * (box.s_lo + box.s_hi);
  out.worst_T = 0.5 * (box.T_lo + box.T_hi);
  out.worst_friction = P.friction_count() != 0 ? VectorXd(0.5 * (box.friction_lo + box.friction_hi))
                                               : VectorXd::Zero(n);
  double covered = 1.0;  // the product of the axes' covered shares
  int worst_axis = -1;
  for (int i = 0; i < n; ++i) {
    SampledRobustOptions o = options;
    o.control.max_seconds = deadline.Remaining();
    if (deadline.Passed()) {
      out.outcome = {Verdict::kUndecided, Termination::kTimeLimit, "",
                     "the time limit stopped the covering"};
      out.note = out.outcome.message;
      covered = 0.0;
      break;
    }
    const SampledRobustExact a = AnalyzeOne(box.Axis(i), AxisGains(gains, i), loop, o);
    out.cells += a.cells;
    out.evaluations += a.evaluations;
    covered *= 1.0 - a.uncovered_share;
    if (a.worst_T.size() == 1) {
      if (!box.s_common) out.worst_s[i] = a.worst_s[0];
      out.worst_T[i] = a.worst_T[0];
      out.worst_friction[i] = a.worst_friction[0];
      if (worst_axis < 0 || a.worst_spectral_radius > out.worst_spectral_radius ||
          a.worst_verdict == HurwitzVerdict::Decision::kUnstable) {
        worst_axis = i;
        out.worst_spectral_radius = a.worst_spectral_radius;
        out.worst_verdict = a.worst_verdict;
        if (box.s_common) out.worst_s.setConstant(a.worst_s[0]);
      }
    }
    if (a.outcome.refuted()) {  // that axis's point is not Schur: nor is the loop there
      out.outcome = a.outcome;
      out.note = "axis " + std::to_string(i) + ": " + a.outcome.message;
      out.outcome.message = out.note;
      out.uncovered_share = 1.0;  // as for one box: a refuted box is not covered
      return out;
    }
    if (!a.outcome.proved() && out.outcome.proved()) {
      out.outcome = a.outcome;
      out.note = "axis " + std::to_string(i) + ": " + a.note;
      out.outcome.message = out.note;
    }
    if (a.outcome.termination == Termination::kTimeLimit) break;
  }
  if (!out.outcome.proved()) out.uncovered_share = std::max(0.0, 1.0 - covered);
  return out;
}

IntervalSet SampledRobustExactOmegaIntervals(const RobustBox& box, const ScaledGains& gains,
                                             const SampledLoop& loop, const IntervalSet& within,
                                             const LogScanOptions& scan,
                                             const SampledRobustOptions& options) {
  if (!SampledRobustExactNotApplicable(box).empty()) {
    IntervalSet none;
    none.range_lo = scan.lo;
    none.range_hi = scan.hi;
    return none;
  }
  ScaledGains g = gains;
  return internal::OmegaSetWithin(within, scan, true, [&](double w) {
    g.omega = w;
    return AnalyzeSampledRobustExact(box, ToPhysical(g), loop, options).outcome.verdict;
  });
}

}  // namespace adrcert
