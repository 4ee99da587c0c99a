#include "sampled_box.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "adrcert/numerics/enclosed_exp.h"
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

bool HasFrictionRange(const RobustBox& box) {
  const auto nonzero = [](const VectorXd& v) { return v.size() != 0 && (v.array() != 0.0).any(); };
  return nonzero(box.friction_lo) || nonzero(box.friction_hi);
}

ParameterCell WholeCell(const SampledBoxProblem& P) {
  const RobustBox& box = P.box;
  const int n = P.n, k = P.scale_count(), f = P.friction_count();
  CheckVectorSize(box.T_lo, n, "box.T_lo");
  CheckVectorSize(box.T_hi, n, "box.T_hi");
  CheckVectorSize(box.s_lo, n, "box.s_lo");
  CheckVectorSize(box.s_hi, n, "box.s_hi");
  ParameterCell whole{VectorXd(k + n + f), VectorXd(k + n + f)};
  whole.lo.head(k) = box.s_lo.head(k);
  whole.hi.head(k) = box.s_hi.head(k);
  whole.lo.segment(k, n) = box.T_lo;
  whole.hi.segment(k, n) = box.T_hi;
  for (int j = 0; j < k + n; ++j)
    if (!(whole.lo[j] <= whole.hi[j]) || !(whole.lo[j] >= 0.0) || !std::isfinite(whole.hi[j]))
      Fail("box", Num(whole.lo[j]) + " .. " + Num(whole.hi[j]), "ranges 0 <= lo <= hi, finite");
  if (f != 0) {
    CheckVectorSize(box.friction_lo, n, "box.friction_lo");
    CheckVectorSize(box.friction_hi, n, "box.friction_hi");
    whole.lo.tail(n) = box.friction_lo;
    whole.hi.tail(n) = box.friction_hi;
    for (int j = k + n; j < k + 2 * n; ++j)
      if (!(whole.lo[j] <= whole.hi[j]) || !std::isfinite(whole.lo[j]) ||
          !std::isfinite(whole.hi[j]))
        Fail("box.friction", Num(whole.lo[j]) + " .. " + Num(whole.hi[j]),
             "slope ranges lo <= hi, finite");
  }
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
  for (Eigen::Index j = k; by_model && j < k + P.n; ++j)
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
      m = j < k           ? (c.hi[j] - c.lo[j]) / (c.hi[j] + c.lo[j])
          : j >= k + P.n  ? 0.5 * h * (c.hi[j] - c.lo[j])  // a friction slope: h·δ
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
  const double mid = split >= k && split < k + P.n && c.lo[split] > 0.0
                         ? std::sqrt(c.lo[split] * c.hi[split])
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
  if (P.friction_count() != 0) {
    range.friction_lo = P.Friction(c.lo);
    range.friction_hi = P.Friction(c.hi);
  }
  return EnclosedSampledLoopMatrix(plant, P.gains, P.box.w_c, P.loop, range);
}

namespace {

// Rows r … r+rows, columns c … c+cols of every coefficient.
MultiTaylor BlockOf(const MultiTaylor& F, Eigen::Index r, Eigen::Index c, Eigen::Index rows,
                    Eigen::Index cols) {
  const auto b = [&](const EnclosedMatrix& m) -> EnclosedMatrix {
    if (m.mid.size() == 0) return m;
    return {m.mid.block(r, c, rows, cols), m.rad.block(r, c, rows, cols)};
  };
  MultiTaylor out;
  out.c0 = b(F.c0);
  for (const EnclosedMatrix& m : F.c1) out.c1.push_back(b(m));
  out.R = b(F.R);
  return out;
}

// A_d's first-order model over a cell of a box with a friction range. The plant over one
// period is one Van Loan exponential of d/dt [x1 x2 u a] = [0 I 0 0; 0 −diag(δ) B 0;
// 0 0 −τ τ; 0 0 0 0] (τ = 1/T), whose matrix M(t) = M0 + Σ_j t_j M_j is affine in the
// cell's coordinates (s, τ and δ each in its own entries): c0 = exp(M0); c1_j = the (1, 2)
// block of exp([M0 M_j; 0 M0]); and F(t) − c0 − Σ t_j c1_j, the integral of the second
// derivative along d(t) = Σ t_j M_j, lies in the (1, 3) block of exp([X Y 0; 0 X Y; 0 0 X])
// for X = M0 ± W and Y = ±W, W = Σ_j |M_j| (each exponential EnclosedExp's; the derivative
// and remainder in double, enclosed_exp.h). The observer's rows do not move over the cell.
MultiTaylor FrictionCellModel(const SampledBoxProblem& P, const ParameterCell& c) {
  const int n = P.n, k = P.scale_count(), N4 = 4 * n;
  const double h = P.loop.period, u = RoundingGamma(1.0);
  const VectorXd mid = 0.5 * (c.lo + c.hi);
  const int p = static_cast<int>(c.lo.size());
  MatrixXd X0 = MatrixXd::Zero(N4, N4), X0r = MatrixXd::Zero(N4, N4);
  std::vector<MatrixXd> M(static_cast<std::size_t>(p), MatrixXd::Zero(N4, N4));
  const VectorXd s_lo = P.S(c.lo), s_hi = P.S(c.hi), sc = 0.5 * (s_lo + s_hi);
  const VectorXd sr = ((s_hi - sc).cwiseMax(sc - s_lo)) * (1.0 + 4.0 * u);
  const VectorXd T_lo = P.T(c.lo), T_hi = P.T(c.hi);
  const VectorXd f_lo = P.Friction(c.lo), f_hi = P.Friction(c.hi);
  for (int i = 0; i < n; ++i) {
    X0(i, n + i) = h;
    for (int j = 0; j < n; ++j) X0(n + i, 2 * n + j) = h * sc[i] * P.box.B_ref(i, j);
    if (!(T_lo[i] > 0.0)) Fail("box.T_lo", Num(T_lo[i]), "a lag > 0 with a friction range");
    const double t_lo = (1.0 / T_hi[i]) * (1.0 - 2.0 * u), t_hi = (1.0 / T_lo[i]) * (1.0 + 2.0 * u);
    const double tm = 0.5 * (t_lo + t_hi), tr = std::max(t_hi - tm, tm - t_lo) * (1.0 + 4.0 * u);
    X0(2 * n + i, 2 * n + i) = -h * tm;
    X0(2 * n + i, 3 * n + i) = h * tm;
    M[static_cast<std::size_t>(k + i)](2 * n + i, 2 * n + i) = -h * tr;
    M[static_cast<std::size_t>(k + i)](2 * n + i, 3 * n + i) = h * tr;
    const double fm = 0.5 * (f_lo[i] + f_hi[i]);
    const double fr = std::max(f_hi[i] - fm, fm - f_lo[i]) * (1.0 + 4.0 * u);
    X0(n + i, n + i) = -h * fm;
    M[static_cast<std::size_t>(k + n + i)](n + i, n + i) = -h * fr;
  }
  for (int j = 0; j < k; ++j) {  // the scales: one for every axis, or one per row of B
    MatrixXd& D = M[static_cast<std::size_t>(j)];
    for (int i = 0; i < n; ++i) {
      if (k != 1 && i != j) continue;
      for (int q = 0; q < n; ++q) D(n + i, 2 * n + q) = h * sr[k == 1 ? 0 : i] * P.box.B_ref(i, q);
    }
  }
  // Each entry of X0 and of the directions: a few roundings (γ_4 of its size).
  X0r = RoundingGamma(4.0) * X0.cwiseAbs();
  MatrixXd W = MatrixXd::Zero(N4, N4);
  for (MatrixXd& D : M) W += D.cwiseAbs() * (1.0 + RoundingGamma(4.0));
  W *= 1.0 + RoundingGamma(static_cast<double>(p) + 1.0);
  MultiTaylor plant;
  plant.c0 = EnclosedExp(X0, X0r);
  plant.c1.assign(static_cast<std::size_t>(p), EnclosedMatrix::Exact(MatrixXd::Zero(N4, N4)));
  for (int j = 0; j < p; ++j) {
    if (!(c.hi[j] > c.lo[j])) continue;
    const MatrixXd& D = M[static_cast<std::size_t>(j)];
    MatrixXd Z = MatrixXd::Zero(2 * N4, 2 * N4), Zr = MatrixXd::Zero(2 * N4, 2 * N4);
    Z.topLeftCorner(N4, N4) = Z.bottomRightCorner(N4, N4) = X0;
    Z.topRightCorner(N4, N4) = D;
    Zr.topLeftCorner(N4, N4) = Zr.bottomRightCorner(N4, N4) = X0r;
    Zr.topRightCorner(N4, N4) = RoundingGamma(4.0) * D.cwiseAbs();
    const EnclosedMatrix E1 = EnclosedExp(Z, Zr, ExpPrecision::kDouble);
    plant.c1[static_cast<std::size_t>(j)] = {E1.mid.topRightCorner(N4, N4),
                                             E1.rad.topRightCorner(N4, N4)};
  }
  MatrixXd Z2 = MatrixXd::Zero(3 * N4, 3 * N4), Z2r = MatrixXd::Zero(3 * N4, 3 * N4);
  for (int b = 0; b < 3; ++b) {
    Z2.block(b * N4, b * N4, N4, N4) = X0;
    Z2r.block(b * N4, b * N4, N4, N4) = X0r + W;
  }
  for (int b = 0; b < 2; ++b) Z2r.block(b * N4, (b + 1) * N4, N4, N4) = W;
  const EnclosedMatrix E2 = EnclosedExp(Z2, Z2r * kRadiusInflation, ExpPrecision::kDouble);
  plant.R = {MatrixXd::Zero(N4, N4),
             (E2.mid.topRightCorner(N4, N4).cwiseAbs() + E2.rad.topRightCorner(N4, N4)) *
                 kRadiusInflation};
  // The observer's rows from the loop at a point of the box (once per box); the plant's rows
  // from the model.
  if (!P.law->observer_rows) {
    EnclosedMatrix base = CellMatrix(P, ParameterCell{mid, mid});
    base.mid.topRows(3 * n).setZero();
    base.rad.topRows(3 * n).setZero();
    P.law->observer_rows = std::move(base);
  }
  const Eigen::Index N = P.law->observer_rows->mid.cols();
  MultiTaylor Ad = MultiTaylor::Constant(*P.law->observer_rows);
  SetBlock(Ad, 0, 0, BlockOf(plant, 0, 0, 3 * n, 3 * n));
  const MultiTaylor Gam = BlockOf(plant, 0, 3 * n, 3 * n, n);
  if (P.loop.delay) {
    SetBlock(Ad, 0, N - n, Gam);
  } else {
    SetBlock(
        Ad, 0, 3 * n,
        Multiply(Gam, MultiTaylor::Constant(SampledLawMatrix(P.box.B_model, P.gains, P.box.w_c))));
  }
  return Ad;
}

}  // namespace

MultiTaylor CellModel(const SampledBoxProblem& P, const ParameterCell& c) {
  if (!P.law) P.law = SampledLoopBoxLaw(P.gains, P.box.w_c, P.loop);
  if (P.friction_count() != 0) return FrictionCellModel(P, c);
  const SampledBoxCell cell{P.box.B_ref,    P.box.B_model, P.S(c.lo), P.S(c.hi),
                            P.box.s_common, P.T(c.lo),     P.T(c.hi)};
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
