#include "sampled_box.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "adrcert/numerics/verified.h"
#include "common/check.h"
#include "sampled_cover.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::string CellBudgetError(int max_cells) {
  if (max_cells < 1) return "max_cells = " + std::to_string(max_cells) + ": expected >= 1";
  return {};
}

ParameterCell WholeCell(const SampledBoxProblem& P) {
  const RobustBox& box = P.box;
  const int n = P.n, k = P.scale_count();
  CheckVectorSize(box.T_lo, n, "box.T_lo");
  CheckVectorSize(box.T_hi, n, "box.T_hi");
  CheckVectorSize(box.s_lo, n, "box.s_lo");
  CheckVectorSize(box.s_hi, n, "box.s_hi");
  ParameterCell whole{VectorXd(k + n), VectorXd(k + n)};
  whole.lo.head(k) = box.s_lo.head(k);
  whole.hi.head(k) = box.s_hi.head(k);
  whole.lo.tail(n) = box.T_lo;
  whole.hi.tail(n) = box.T_hi;
  for (int j = 0; j < k + n; ++j)
    if (!(whole.lo[j] <= whole.hi[j]) || !(whole.lo[j] >= 0.0) || !std::isfinite(whole.hi[j]))
      Fail("box", Num(whole.lo[j]) + " .. " + Num(whole.hi[j]), "ranges 0 <= lo <= hi, finite");
  return whole;
}

double Share(const ParameterCell& c, const VectorXd& width) {
  double v = 1.0;
  for (Eigen::Index j = 0; j < width.size(); ++j)
    if (width[j] > 0.0) v *= (c.hi[j] - c.lo[j]) / width[j];
  return v;
}

std::optional<std::pair<ParameterCell, ParameterCell>> Split(const SampledBoxProblem& P,
                                                             const ParameterCell& c,
                                                             const VectorXd& width,
                                                             const MultiTaylor* model) {
  const int k = P.scale_count();
  const double h = P.loop.period;
  // With a model, and no lag range from 0 (enclosed whole, without a first-order term): the
  // coordinate of the largest first-order term.
  bool by_model = model != nullptr;
  for (Eigen::Index j = k; by_model && j < width.size(); ++j)
    if (c.hi[j] > c.lo[j] && !(c.lo[j] > 0.0)) by_model = false;
  int split = -1;
  double best = 0.0;
  for (Eigen::Index j = 0; j < width.size(); ++j) {
    if (!(c.hi[j] > c.lo[j])) continue;
    double m = 0.0;
    if (by_model) {
      const auto J = static_cast<std::size_t>(j);
      m = J < model->c1.size() && model->c1[J].mid.size() != 0 ? model->c1[J].mid.norm() : 0.0;
    } else {
      m = j < k          ? (c.hi[j] - c.lo[j]) / (c.hi[j] + c.lo[j])
          : c.lo[j] > 0.0 ? 0.5 * h * (1.0 / c.lo[j] - 1.0 / c.hi[j])
                          : 16.0 * c.hi[j] / h;
    }
    if (m > best) {
      best = m;
      split = static_cast<int>(j);
    }
  }
  if (split < 0 && by_model) return Split(P, c, width);
  if (split < 0 || (c.hi[split] - c.lo[split]) < 1e-12 * width[split]) return std::nullopt;
  ParameterCell a = c, b = c;
  const double mid = split >= k && c.lo[split] > 0.0 ? std::sqrt(c.lo[split] * c.hi[split])
                                                     : 0.5 * (c.lo[split] + c.hi[split]);
  a.hi[split] = mid;
  b.lo[split] = mid;
  return std::make_pair(std::move(a), std::move(b));
}

EnclosedMatrix CellMatrix(const SampledBoxProblem& P, const ParameterCell& c) {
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

MultiTaylor CellModel(const SampledBoxProblem& P, const ParameterCell& c) {
  const SampledBoxCell cell{P.box.B_ref,    P.box.B_model, P.S(c.lo), P.S(c.hi),
                            P.box.s_common, P.T(c.lo),     P.T(c.hi)};
  if (!P.law) P.law = SampledLoopBoxLaw(P.gains, P.box.w_c, P.loop);
  return SampledLoopBoxModel(cell, *P.law, P.loop);
}

IntervalSet OmegaSetWithin(const IntervalSet& within, const LogScanOptions& scan, bool bracket,
                           const std::function<Verdict(double)>& verdict) {
  std::map<double, Verdict> seen;
  const auto at = [&](double w) {
    const auto it = seen.find(w);
    if (it != seen.end()) return it->second;
    return seen.emplace(w, verdict(w)).first->second;
  };
  // Searched over within's own range (the nominal sampled set starts where ωh ≈ 1e-6): an
  // interval from the start of one of within's that starts at its range start does too.
  LogScanOptions sub = scan;
  sub.lo = std::max(scan.lo, within.range_lo);
  sub.hi = within.range_hi > sub.lo ? std::min(scan.hi, within.range_hi) : scan.hi;
  IntervalSet set = FindIntervalsWithin(within, sub, at, [](const Interval& ev, Interval& iv) {
    if (ev.lo_at_range_start && iv.lo == ev.lo) iv.lo_at_range_start = true;
  });
  set.range_lo = sub.lo;
  set.range_hi = sub.hi;
  if (bracket) {
    const int undecided = set.undecided;
    VerifyIntervals(set, at, scan.relative_tolerance);
    set.undecided = undecided;
  }
  set.evaluations = static_cast<int>(seen.size());
  return set;
}

}  // namespace adrcert::internal
