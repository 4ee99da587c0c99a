#include "adrcert/analysis/sampled_loop.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adrcert/common/fields.h"
#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/taylor_box.h"
#include "numerics/multi_taylor.h"
#include "sampled_cover.h"
#include "common/check.h"

namespace adrcert {

using Eigen::MatrixXd;

namespace {

// The observer's Van Loan matrix [A_o L e2; 0 0 0]·h (5×5).
Eigen::Matrix<double, 5, 5> ObserverVanLoan(double K1, double K2, double K3, double h) {
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M.block<3, 3>(0, 0) << -K1, 1, 0, -K2, 0, 1, -K3, 0, 0;
  M.col(3).head<3>() << K1, K2, K3;
  M(1, 4) = 1.0;
  return M * h;
}

// One lag axis [ξ1 ξ2 u]' = [ξ2; u; T⁻¹(a − u)] with a held, as Van Loan's [A B; 0 0]·h (4×4):
// x2 = x2(0) + B ∫u, x1 = x1(0) + h x2(0) + B ∫∫u, and u is per axis, so the plant's one-step
// map is B times these scalars.
Eigen::Matrix4d LagAxisVanLoan(double T, double h) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Zero();
  M(0, 1) = 1.0;
  M(1, 2) = 1.0;
  M(2, 2) = -1.0 / T;
  M(2, 3) = 1.0 / T;
  return M * h;
}

// The lag axis's one-step map (the exponential of LagAxisVanLoan, rows ξ1, ξ2, u and the
// columns of u and the held input a that A_d uses) for every lag T in [0, T_hi], from its
// closed form with e = e^{−h/T}, q = T(1 − e):
//   u⁺  = e u + (1 − e) a,   ξ2⁺ = ξ2 + q u + (h − q) a,
//   ξ1⁺ = ξ1 + h ξ2 + T(h − q) u + (h²/2 − T h + T q) a.
// On [0, T_hi]: e ∈ [0, e_hi], e_hi = e^{−h/T_hi} (increasing in T); q ∈ [0, T_hi]
// (0 ≤ q ≤ T); T(h − q) ∈ [0, T_hi h] (q ≤ h: e ≥ 1 − h/T); h²/2 − T h + T q ∈
// [h²/2 − T_hi h, h²/2 + T_hi²]. Each entry's interval is widened by its rounding.
EnclosedMatrix LagAxisFromZero(double T_hi, double h) {
  EnclosedMatrix E = EnclosedMatrix::Exact(MatrixXd::Identity(4, 4));
  E.mid(0, 1) = h;
  E.rad(0, 1) = RoundingGamma(1.0) * h;
  // Each bound is a few operations on terms of at most `scale`: its rounding is within
  // γ_4·scale.
  const auto set = [&E](int r, int c, double lo, double hi, double scale) {
    E.mid(r, c) = 0.5 * (lo + hi);
    E.rad(r, c) = (0.5 * (hi - lo) + RoundingGamma(4.0) * scale) * kRadiusInflation +
                  std::numeric_limits<double>::denorm_min();
  };
  // e_hi ≥ e^{−h/T_hi}: the quotient taken down by its rounding, exp's own up.
  const double e_hi =
      T_hi > 0.0 ? std::exp(-(h / T_hi) * (1.0 - RoundingGamma(1.0))) * (1.0 + RoundingGamma(2.0))
                 : 0.0;
  const double qmax = std::min(T_hi, h);
  set(2, 2, 0.0, std::min(1.0, e_hi), 1.0);
  set(2, 3, std::max(0.0, 1.0 - e_hi), 1.0, 1.0);
  set(1, 2, 0.0, qmax, qmax);
  set(1, 3, h - qmax, h, h);
  set(0, 2, 0.0, T_hi * h, T_hi * h);
  set(0, 3, 0.5 * h * h - T_hi * h, 0.5 * h * h + T_hi * T_hi, h * h + T_hi * h + T_hi * T_hi);
  return E;
}

// The radius of a Van Loan matrix formed in double from a gain box and a period box:
// entries x·h with |x̃ − x| ≤ x_rad, |h̃ − h| ≤ h_rad differ from the computed x·h by at most
// |x|h_rad + x_rad(h + h_rad) + γ_2|x h| (two roundings an entry: the product and, for
// −h/T, the quotient).
template <class M>
MatrixXd VanLoanRadius(const M& X, const M& factor_rad, double h, double h_rad) {
  const MatrixXd Xa = X.cwiseAbs();
  return (Xa * (h_rad / h) + factor_rad * (h + h_rad) + RoundingGamma(2.0) * Xa) *
         kRadiusInflation;
}

// The pieces of A_d, of a value type V: EnclosedMatrix (a box) or TaylorBox (a model over a
// cell of ω or of the period).
template <class V>
struct LoopPieces {
  std::vector<V> lag;       // per axis: exp of LagAxisVanLoan (4×4)
  std::vector<V> observer;  // per axis: exp of ObserverVanLoan, or Euler's I + X (5×5)
  V h;                      // h·1 (n×n)
  V K;                      // the law's [−Kp −Kd −c·1] (n×3n)
  EnclosedMatrix B;         // the plant's B (empty: plant.B exactly)
  std::optional<V> Bv;      // the plant's B as a model (MultiTaylor: B = diag(s)·B_ref)
};

template <class V>
V Zeros(Eigen::Index r, Eigen::Index c) {
  const EnclosedMatrix z = EnclosedMatrix::Exact(MatrixXd::Zero(r, c));
  if constexpr (std::is_same_v<V, TaylorBox>) return TaylorBox::Constant(z);
  else if constexpr (std::is_same_v<V, MultiTaylor>) return MultiTaylor::Constant(z);
  else return z;
}

template <class V>
V Lift(const EnclosedMatrix& m) {
  if constexpr (std::is_same_v<V, TaylorBox>) return TaylorBox::Constant(m);
  else if constexpr (std::is_same_v<V, MultiTaylor>) return MultiTaylor::Constant(m);
  else return m;
}

// A_d from its pieces (eq. of sampled_loop.h): the plant's blocks B·diag(e) of the lag axes'
// maps, the observer's blocks, and the law v = B0⁻¹K ẑ.
template <class V>
V AssemblePieces(const Plant& plant, const LoopPieces<V>& p, bool delay) {
  const int n = plant.n();
  const int N = delay ? 7 * n : 6 * n;
  V Ad = Zeros<V>(N, N);
  // e[r][c]: n×n diagonal, row r, column c of the lag axes' maps.
  std::array<std::array<V, 4>, 3> e;
  for (auto& row : e)
    for (V& m : row) m = Zeros<V>(n, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r)
      for (int c = 2; c < 4; ++c) SetEntry(e[r][c], i, i, p.lag[i], r, c);
  const V B = p.Bv ? *p.Bv : Lift<V>(p.B.mid.size() != 0 ? p.B : EnclosedMatrix::Exact(plant.B));
  const V I = Lift<V>(EnclosedMatrix::Exact(MatrixXd::Identity(n, n)));
  SetBlock(Ad, 0, 0, I);
  SetBlock(Ad, 0, n, p.h);
  SetBlock(Ad, n, n, I);
  SetBlock(Ad, 0, 2 * n, Multiply(B, e[0][2]));
  SetBlock(Ad, n, 2 * n, Multiply(B, e[1][2]));
  SetBlock(Ad, 2 * n, 2 * n, e[2][2]);
  // Bdp: the held input's column blocks.
  V Bdp = Zeros<V>(3 * n, n);
  SetBlock(Bdp, 0, 0, Multiply(B, e[0][3]));
  SetBlock(Bdp, n, 0, Multiply(B, e[1][3]));
  SetBlock(Bdp, 2 * n, 0, e[2][3]);
  // Observer blocks on [ẑ1; ẑ2; ẑ3] (block r, axis i at r·n + i).
  V Phi = Zeros<V>(3 * n, 3 * n), Gy = Zeros<V>(3 * n, n), Gw = Zeros<V>(3 * n, n);
  for (int i = 0; i < n; ++i)
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) SetEntry(Phi, r * n + i, c * n + i, p.observer[i], r, c);
      SetEntry(Gy, r * n + i, i, p.observer[i], r, 3);
      SetEntry(Gw, r * n + i, i, p.observer[i], r, 4);
    }
  // v = B0⁻¹ K ẑ: F = B0⁻¹K, and B0 F = K exactly.
  const EnclosedMatrix B0inv = EnclosedInverse(plant.B_model);
  if (B0inv.mid.size() == 0)
    throw std::domain_error("the sampled loop: B_model cannot be inverted in double precision");
  const V F = Multiply(Lift<V>(B0inv), p.K);
  SetBlock(Ad, 3 * n, 0, Gy);  // y = x1
  if (delay) {  // a = v_prev; v_prev⁺ = F ẑ
    SetBlock(Ad, 3 * n, 3 * n, Phi);
    SetBlock(Ad, 0, 6 * n, Bdp);
    SetBlock(Ad, 3 * n, 6 * n, Multiply(Gw, Lift<V>(EnclosedMatrix::Exact(plant.B_model))));
    SetBlock(Ad, 6 * n, 3 * n, F);
  } else {  // a = F ẑ: the observer's Γw B0 F = Γw K
    SetBlock(Ad, 0, 3 * n, Multiply(Bdp, F));
    SetBlock(Ad, 3 * n, 3 * n, Add(Phi, Multiply(Gw, p.K)));
  }
  return Ad;
}

void CheckLoop(const Plant& plant, const PhysicalGains& g, double h) {
  const int n = plant.n();
  internal::CheckSizeOf(plant.B_model, n, "plant.B_model", "plant.B");
  internal::CheckVectorSize(plant.T, n, "plant.T");
  for (const Eigen::VectorXd* v : {&g.Kp, &g.Kd, &g.K1, &g.K2, &g.K3})
    internal::CheckVectorSize(*v, n, "gains");
  if (!(h > 0.0) || !std::isfinite(h))
    internal::Fail("period", internal::Num(h), "a positive sample period [s]");
}

// A lag range [lo, hi] of `owner` (its fields owner.T_lo, owner.T_hi): 0 ≤ lo ≤ hi, finite.
void CheckLagRange(double lo, double hi, const std::string& owner) {
  if (!(lo >= 0.0 && lo <= hi && std::isfinite(hi)))
    internal::Fail(owner + ".T_lo, " + owner + ".T_hi",
                   internal::Num(lo) + ", " + internal::Num(hi), "0 <= T_lo <= T_hi, finite");
}

// The law's [−Kp −Kd −c·1] (c = 1 with w_c = ẑ3), the gains' radii `rad` on Kp and Kd.
EnclosedMatrix LawGainMatrix(const PhysicalGains& g, const PhysicalGains& rad,
                             DisturbanceCompensation wc) {
  const int n = static_cast<int>(g.Kp.size());
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd Kmat(n, 3 * n);
  Kmat << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -c * MatrixXd::Identity(n, n);
  EnclosedMatrix K = EnclosedMatrix::Exact(Kmat);
  K.rad.leftCols(n).diagonal() = rad.Kp;
  K.rad.middleCols(n, n).diagonal() = rad.Kd;
  return K;
}

// The pieces that do not depend on the plant: h·1, each axis's observer map (the gains'
// radii `rad` and the period's h_rad enclosed) and the law's K, into p.
template <class Exp>
void LawPieces(const PhysicalGains& g, const PhysicalGains& rad, DisturbanceCompensation wc,
               const SampledLoop& loop, double h_rad, const Exp& exp_box,
               LoopPieces<EnclosedMatrix>& p) {
  const int n = static_cast<int>(g.Kp.size());
  const double h = loop.period;
  // h·1: exact, but for the range of periods.
  p.h = EnclosedMatrix{h * MatrixXd::Identity(n, n), h_rad * MatrixXd::Identity(n, n)};
  for (int i = 0; i < n; ++i) {
    EnclosedMatrix E;
    const Eigen::Matrix<double, 5, 5> X = ObserverVanLoan(g.K1[i], g.K2[i], g.K3[i], h);
    // The gains' radii in the places of ObserverVanLoan's gains (before the factor h).
    Eigen::Matrix<double, 5, 5> Xg = Eigen::Matrix<double, 5, 5>::Zero();
    Xg.col(0).head<3>() << rad.K1[i], rad.K2[i], rad.K3[i];
    Xg.col(3).head<3>() = Xg.col(0).head<3>();
    const MatrixXd X_rad = VanLoanRadius(X, Xg, h, h_rad);
    if (loop.observer == ObserverDiscretization::kForwardEuler) {
      // Φ = I + h A_o, Γy = h L, Γw = h e2: two roundings an entry at most.
      E.mid = X;
      E.mid.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity();
      E.rad = RoundingGamma(2.0) * (E.mid.cwiseAbs() + MatrixXd::Identity(5, 5)) + X_rad;
    } else {
      E = exp_box(X, X_rad);
    }
    p.observer.push_back(E);
  }
  p.K = LawGainMatrix(g, rad, wc);
}

// The per-axis discretizations and the assembly of A_d, for a box of exponentials
// (EnclosedExp, given each Van Loan matrix and its input radius) or midpoints only
// (BalancedExp, radius zero). `range` widens the gains and the period to a box.
template <class Exp>
LoopPieces<EnclosedMatrix> EnclosedPieces(const Plant& plant, const PhysicalGains& g,
                                          DisturbanceCompensation wc, const SampledLoop& loop,
                                          const SampledLoopRange& range, const Exp& exp_box) {
  const int n = plant.n();
  CheckLoop(plant, g, loop.period);
  const double h = loop.period;
  if (range.gains_rad.n() != 0)
    for (const Eigen::VectorXd* v : {&range.gains_rad.Kp, &range.gains_rad.Kd,
                                     &range.gains_rad.K1, &range.gains_rad.K2, &range.gains_rad.K3})
      internal::CheckVectorSize(*v, n, "range.gains_rad");
  if (!(range.period_rad >= 0.0 && range.period_rad < h))
    internal::Fail("range.period_rad", internal::Num(range.period_rad),
                   "a radius in [0, period)");
  const double h_rad = range.period_rad;
  // The range's gains and the gains' own radius (GainsRadius: the loop's gains as given).
  PhysicalGains rad = GainsRadius(g);
  if (range.gains_rad.n() != 0) {
    rad.Kp += range.gains_rad.Kp.cwiseAbs();
    rad.Kd += range.gains_rad.Kd.cwiseAbs();
    rad.K1 += range.gains_rad.K1.cwiseAbs();
    rad.K2 += range.gains_rad.K2.cwiseAbs();
    rad.K3 += range.gains_rad.K3.cwiseAbs();
  }
  const bool lag_range = range.T_lo.size() != 0 || range.T_hi.size() != 0;
  if (lag_range) {
    internal::CheckVectorSize(range.T_lo, n, "range.T_lo");
    internal::CheckVectorSize(range.T_hi, n, "range.T_hi");
    for (int i = 0; i < n; ++i) CheckLagRange(range.T_lo[i], range.T_hi[i], "range");
    if (h_rad != 0.0)
      internal::Fail("range.period_rad", internal::Num(h_rad), "0 with a lag range");
  }
  LoopPieces<EnclosedMatrix> p;
  for (int i = 0; i < n; ++i) {
    if (lag_range && range.T_lo[i] == 0.0) {
      p.lag.push_back(LagAxisFromZero(range.T_hi[i], h));
      continue;
    }
    const double T = lag_range ? 0.5 * (range.T_lo[i] + range.T_hi[i]) : plant.T[i];
    const Eigen::Matrix4d X = LagAxisVanLoan(T, h);
    Eigen::Matrix4d factor_rad = Eigen::Matrix4d::Zero();
    if (lag_range) {  // |1/T̃ − 1/T| over [T_lo, T_hi], with the rounding of the three quotients
      const double r = std::max(1.0 / range.T_lo[i] - 1.0 / T, 1.0 / T - 1.0 / range.T_hi[i]);
      factor_rad(2, 2) = factor_rad(2, 3) =
          (std::max(r, 0.0) + RoundingGamma(3.0) / range.T_lo[i]) * kRadiusInflation;
    }
    p.lag.push_back(exp_box(X, VanLoanRadius(X, factor_rad, h, h_rad)));
  }
  if (range.B_rad.size() != 0) {
    internal::CheckSizeOf(range.B_rad, n, "range.B_rad", "plant.B");
    p.B = {plant.B, range.B_rad.cwiseAbs()};
  }
  LawPieces(g, rad, wc, loop, h_rad, exp_box, p);
  return p;
}

template <class Exp>
EnclosedMatrix AssembleSampledLoop(const Plant& plant, const PhysicalGains& g,
                                   DisturbanceCompensation wc, const SampledLoop& loop,
                                   const SampledLoopRange& range, const Exp& exp_box) {
  return AssemblePieces(plant, EnclosedPieces(plant, g, wc, loop, range, exp_box), loop.delay);
}

EnclosedMatrix Block(const EnclosedMatrix& m, Eigen::Index r, Eigen::Index c, Eigen::Index rows,
                     Eigen::Index cols) {
  return {m.mid.block(r, c, rows, cols), m.rad.block(r, c, rows, cols)};
}

// The lag axis's map over every lag of [T_lo, T_hi], 0 < T_lo < T_hi, as a model in its own
// parameter t ∈ [−1, 1] (index `param`): in τ = 1/T ∈ [τc − ρ, τc + ρ] the Van Loan matrix is
// X(t) = X0 + tY, X0 = h(A + τc E), Y = ρhE, affine, so with F(t) = exp(X(t)):
// F(0) = exp(X0); F'(0) = the (1, 2) block of exp([X0 Y; 0 X0]) (Van Loan); and
// F(t) − F(0) − tF'(0) = t²·F''(ξ)/2 entrywise, F''(ξ)/2 the (1, 3) block of
// exp([X_ξ Y 0; 0 X_ξ Y; 0 0 X_ξ]), enclosed for every ξ ∈ [−1, 1] by the radius |Y| on X.
MultiTaylor LagAxisModel(double T_lo, double T_hi, double h, int param) {
  const double u = RoundingGamma(1.0);
  const double tau_lo = (1.0 / T_hi) * (1.0 - 2.0 * u), tau_hi = (1.0 / T_lo) * (1.0 + 2.0 * u);
  const double tc = 0.5 * (tau_lo + tau_hi);
  const double rho = std::max(tau_hi - tc, tc - tau_lo) * (1.0 + 4.0 * u);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero(), E = Eigen::Matrix4d::Zero();
  A(0, 1) = A(1, 2) = h;
  E(2, 2) = -1.0;
  E(2, 3) = 1.0;
  const Eigen::Matrix4d X0 = A + (h * tc) * E;  // one rounding in h·τc
  const Eigen::Matrix4d X0_rad = RoundingGamma(2.0) * X0.cwiseAbs();
  const Eigen::Matrix4d Y = (rho * h) * E, Y_rad = RoundingGamma(1.0) * Y.cwiseAbs();
  MultiTaylor m;
  m.c0 = EnclosedExp(X0, X0_rad);
  MatrixXd M1 = MatrixXd::Zero(8, 8), M1_rad = MatrixXd::Zero(8, 8);
  M1.block<4, 4>(0, 0) = M1.block<4, 4>(4, 4) = X0;
  M1.block<4, 4>(0, 4) = Y;
  M1_rad.block<4, 4>(0, 0) = M1_rad.block<4, 4>(4, 4) = X0_rad;
  M1_rad.block<4, 4>(0, 4) = Y_rad;
  // The derivative and the remainder in double (a few hundred ulps wider, enclosed_exp.h).
  const EnclosedMatrix E1 = EnclosedExp(M1, M1_rad, ExpPrecision::kDouble);
  m.c1.assign(static_cast<std::size_t>(param) + 1, EnclosedMatrix::Exact(MatrixXd::Zero(4, 4)));
  m.c1[static_cast<std::size_t>(param)] = Block(E1, 0, 4, 4, 4);
  MatrixXd M2 = MatrixXd::Zero(12, 12), M2_rad = MatrixXd::Zero(12, 12);
  for (int b = 0; b < 3; ++b) {
    M2.block<4, 4>(4 * b, 4 * b) = X0;
    M2_rad.block<4, 4>(4 * b, 4 * b) = X0_rad + Y.cwiseAbs();
  }
  for (int b = 0; b < 2; ++b) {
    M2.block<4, 4>(4 * b, 4 * b + 4) = Y;
    M2_rad.block<4, 4>(4 * b, 4 * b + 4) = Y_rad;
  }
  const EnclosedMatrix E2 = EnclosedExp(M2, M2_rad, ExpPrecision::kDouble);
  const EnclosedMatrix F2 = Block(E2, 0, 8, 4, 4);
  m.R = {MatrixXd::Zero(4, 4), (F2.mid.cwiseAbs() + F2.rad) * kRadiusInflation};
  return m;
}

// A scalar Taylor model over the cell: c0 + t c1 + t² c2(t), c2(t) ∈ [c2 − c2_rad, c2 + c2_rad].
struct ScalarModel {
  double c0 = 0, c0_rad = 0, c1 = 0, c1_rad = 0, c2 = 0, c2_rad = 0;
};

// x^p for x = center + t·half_width, p ∈ {−2, −1, 0, 1, 2}: the polynomial for p ≥ 0; for
// p < 0, with τ = tδ, δ = w/a < 1, (1 + τ)⁻¹ = 1 − τ + τ²/(1 + τ) and
// (1 + τ)⁻² = 1 − 2τ + τ²(3 + 2τ)/(1 + τ)², whose last factors are monotone in τ.
// Each coefficient carries its rounding (a few operations: γ_8 of its size).
ScalarModel PowerModel(const SampledCell& x, int p) {
  const double a = x.center, w = x.half_width, d = w / a;
  ScalarModel m;
  switch (p) {
    case 0: m.c0 = 1.0; return m;
    case 1: m.c0 = a; m.c1 = w; break;
    case 2: m.c0 = a * a; m.c1 = 2.0 * a * w; m.c2 = w * w; break;
    case -1: {
      m.c0 = 1.0 / a;
      m.c1 = -d / a;
      const double lo = d * d / (a * (1.0 + d)), hi = d * d / (a * (1.0 - d));
      m.c2 = 0.5 * (lo + hi);
      m.c2_rad = 0.5 * (hi - lo);
      break;
    }
    case -2: {
      const double a2 = a * a;
      m.c0 = 1.0 / a2;
      m.c1 = -2.0 * d / a2;
      // (3 + 2τ)/(1 + τ)² decreases in τ: its extremes at τ = ±δ.
      const double lo = d * d * (3.0 + 2.0 * d) / ((1.0 + d) * (1.0 + d) * a2),
                   hi = d * d * (3.0 - 2.0 * d) / ((1.0 - d) * (1.0 - d) * a2);
      m.c2 = 0.5 * (lo + hi);
      m.c2_rad = 0.5 * (hi - lo);
      break;
    }
    default: internal::Fail("PowerModel", std::to_string(p), "a power in [-2, 2]");
  }
  const double g = RoundingGamma(8.0);
  m.c0_rad += g * std::abs(m.c0);
  m.c1_rad += g * std::abs(m.c1);
  m.c2_rad = (m.c2_rad + g * (std::abs(m.c2) + m.c2_rad)) * kRadiusInflation;
  return m;
}

// The diagonal matrix model diag(f_i) of scalar models, or f·M for a fixed matrix M.
TaylorBox DiagonalModel(const std::vector<ScalarModel>& f) {
  const Eigen::Index n = static_cast<Eigen::Index>(f.size());
  TaylorBox out;
  for (EnclosedMatrix* c : {&out.c0, &out.c1, &out.c2})
    *c = EnclosedMatrix::Exact(MatrixXd::Zero(n, n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const ScalarModel& m = f[static_cast<std::size_t>(i)];
    out.c0.mid(i, i) = m.c0, out.c0.rad(i, i) = m.c0_rad;
    out.c1.mid(i, i) = m.c1, out.c1.rad(i, i) = m.c1_rad;
    out.c2.mid(i, i) = m.c2, out.c2.rad(i, i) = m.c2_rad;
  }
  return out;
}

// Σ_k M_k·f_k(t) for fixed matrices M_k (exact) and scalar models f_k.
TaylorBox Combination(const std::vector<std::pair<MatrixXd, ScalarModel>>& terms,
                      Eigen::Index rows, Eigen::Index cols) {
  TaylorBox out;
  for (EnclosedMatrix* c : {&out.c0, &out.c1, &out.c2})
    *c = EnclosedMatrix::Exact(MatrixXd::Zero(rows, cols));
  const double g = RoundingGamma(static_cast<double>(terms.size()) + 1.0);
  for (const auto& [M, f] : terms) {
    const MatrixXd Ma = M.cwiseAbs();
    out.c0.mid += M * f.c0, out.c0.rad += Ma * (f.c0_rad + g * std::abs(f.c0));
    out.c1.mid += M * f.c1, out.c1.rad += Ma * (f.c1_rad + g * std::abs(f.c1));
    out.c2.mid += M * f.c2, out.c2.rad += Ma * (f.c2_rad + g * std::abs(f.c2));
  }
  for (EnclosedMatrix* c : {&out.c0, &out.c1, &out.c2}) c->rad *= kRadiusInflation;
  return out;
}

ScalarModel Scaled(ScalarModel m, double c) {
  // c·m, one rounding more an entry.
  const double g = RoundingGamma(1.0);
  m.c0 *= c, m.c1 *= c, m.c2 *= c;
  m.c0_rad = std::abs(c) * m.c0_rad * kRadiusInflation + g * std::abs(m.c0);
  m.c1_rad = std::abs(c) * m.c1_rad * kRadiusInflation + g * std::abs(m.c1);
  m.c2_rad = std::abs(c) * m.c2_rad * kRadiusInflation + g * std::abs(m.c2);
  return m;
}

// The law's K = [−Kp −Kd −c·1] for per-axis gain models.
TaylorBox LawModel(const std::vector<ScalarModel>& Kp, const std::vector<ScalarModel>& Kd,
                   DisturbanceCompensation wc) {
  const Eigen::Index n = static_cast<Eigen::Index>(Kp.size());
  std::vector<std::pair<MatrixXd, ScalarModel>> terms;
  for (Eigen::Index i = 0; i < n; ++i) {
    MatrixXd at = MatrixXd::Zero(n, 3 * n);
    at(i, i) = -1.0;
    terms.emplace_back(at, Kp[static_cast<std::size_t>(i)]);
    at.setZero();
    at(i, n + i) = -1.0;
    terms.emplace_back(at, Kd[static_cast<std::size_t>(i)]);
  }
  if (wc == DisturbanceCompensation::kObserver) {
    MatrixXd at = MatrixXd::Zero(n, 3 * n);
    at.rightCols(n) = -MatrixXd::Identity(n, n);
    terms.emplace_back(at, PowerModel({1.0, 0.0}, 0));
  }
  return Combination(terms, n, 3 * n);
}

void CheckCell(const SampledCell& x, const char* name) {
  if (!(std::isfinite(x.center) && x.center > 0.0 && std::isfinite(x.half_width) &&
        x.half_width >= 0.0 && x.half_width < x.center))
    internal::Fail(name, internal::Num(x.center) + " ± " + internal::Num(x.half_width),
                   "a cell of positive values");
}

EnclosedMatrix MidpointOnly(const Eigen::Ref<const MatrixXd>& X, const MatrixXd& /*X_rad*/) {
  return EnclosedMatrix::Exact(BalancedExp(X));
}

}  // namespace

DiscreteObserver DiscretizeObserver(double K1, double K2, double K3, double h,
                                    ObserverDiscretization method) {
  DiscreteObserver o;
  if (method == ObserverDiscretization::kForwardEuler) {
    o.Phi << 1 - h * K1, h, 0, -h * K2, 1, h, -h * K3, 0, 1;
    o.Gy = h * Eigen::Vector3d(K1, K2, K3);
    o.Gw = Eigen::Vector3d(0, h, 0);
    return o;
  }
  // Exact zero-order hold: exp([A_o L e2; 0 0 0]·h) (Van Loan, IEEE TAC 23, 1978), balanced.
  const MatrixXd E = BalancedExp(ObserverVanLoan(K1, K2, K3, h));
  o.Phi = E.topLeftCorner(3, 3);
  o.Gy = E.col(3).head(3);
  o.Gw = E.col(4).head(3);
  return o;
}

MatrixXd SampledLoopMatrix(const Plant& plant, const PhysicalGains& g, DisturbanceCompensation wc,
                           const SampledLoop& loop) {
  return AssembleSampledLoop(plant, g, wc, loop, SampledLoopRange{}, MidpointOnly).mid;
}

namespace {

bool HasFriction(const SampledLoopRange& r) {
  return (r.friction_lo.size() != 0 && (r.friction_lo.array() != 0.0).any()) ||
         (r.friction_hi.size() != 0 && (r.friction_hi.array() != 0.0).any());
}

// The plant's rows of A_d with a friction slope range: d/dt [x1 x2 u a] = [0 I 0 0;
// 0 −diag(δ) B 0; 0 0 −T⁻¹ T⁻¹; 0 0 0 0] over one period, one exponential of the whole plant
// (the axes no longer factor through B), its input radius the ranges of B, 1/T and δ and
// the rounding of the products with h. Overwrites rows 0 … 3n of Ad.
void FrictionPlantRows(const Plant& plant, const PhysicalGains& g, DisturbanceCompensation wc,
                       const SampledLoop& loop, const SampledLoopRange& range, EnclosedMatrix& Ad) {
  const int n = plant.n();
  const double h = loop.period;
  internal::CheckVectorSize(range.friction_lo, n, "range.friction_lo");
  internal::CheckVectorSize(range.friction_hi, n, "range.friction_hi");
  if (range.period_rad != 0.0)
    internal::Fail("range.period_rad", internal::Num(range.period_rad), "0 with a friction range");
  const bool lag_range = range.T_lo.size() != 0;
  const double u = RoundingGamma(1.0);
  MatrixXd X = MatrixXd::Zero(4 * n, 4 * n), R = MatrixXd::Zero(4 * n, 4 * n);
  for (int i = 0; i < n; ++i) {
    const double lo = range.friction_lo[i], hi = range.friction_hi[i];
    if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi))
      internal::Fail("range.friction_lo, range.friction_hi",
                     internal::Num(lo) + ", " + internal::Num(hi), "finite slopes, lo <= hi");
    X(i, n + i) = h;
    const double dm = 0.5 * (lo + hi);
    X(n + i, n + i) = -h * dm;
    R(n + i, n + i) =
        h * std::max(hi - dm, dm - lo) * (1.0 + 4.0 * u) + 2.0 * u * std::abs(X(n + i, n + i));
    for (int j = 0; j < n; ++j) {
      X(n + i, 2 * n + j) = h * plant.B(i, j);
      R(n + i, 2 * n + j) =
          (range.B_rad.size() != 0 ? h * range.B_rad(i, j) * (1.0 + 4.0 * u) : 0.0) +
          2.0 * u * std::abs(X(n + i, 2 * n + j));
    }
    // τ = 1/T over the lag range (each quotient rounded outward).
    const double T_lo = lag_range ? range.T_lo[i] : plant.T[i];
    const double T_hi = lag_range ? range.T_hi[i] : plant.T[i];
    if (!(T_lo > 0.0))
      internal::Fail("range.T_lo", internal::Num(T_lo), "a lag > 0 with a friction range");
    const double t_lo = (1.0 / T_hi) * (1.0 - 2.0 * u), t_hi = (1.0 / T_lo) * (1.0 + 2.0 * u);
    const double tm = 0.5 * (t_lo + t_hi);
    const double tr = std::max(t_hi - tm, tm - t_lo) * (1.0 + 4.0 * u);
    X(2 * n + i, 2 * n + i) = -h * tm;
    X(2 * n + i, 3 * n + i) = h * tm;
    R(2 * n + i, 2 * n + i) = R(2 * n + i, 3 * n + i) = h * tr * (1.0 + 4.0 * u) + 2.0 * u * h * tm;
  }
  const EnclosedMatrix E = EnclosedExp(X, R * kRadiusInflation);
  const EnclosedMatrix Phi = Block(E, 0, 0, 3 * n, 3 * n), Gam = Block(E, 0, 3 * n, 3 * n, n);
  // a = F ẑ with F = B0⁻¹K (no delay), else the held v_prev.
  const Eigen::Index N = Ad.mid.cols();
  for (Eigen::Index r = 0; r < 3 * n; ++r) {
    Ad.mid.row(r).setZero();
    Ad.rad.row(r).setZero();
  }
  SetBlock(Ad, 0, 0, Phi);
  if (loop.delay)
    SetBlock(Ad, 0, N - n, Gam);
  else
    SetBlock(Ad, 0, 3 * n, Multiply(Gam, internal::SampledLawMatrix(plant.B_model, g, wc)));
}

}  // namespace

namespace internal {

EnclosedMatrix SampledLawMatrix(const Eigen::MatrixXd& B_model, const PhysicalGains& g,
                                DisturbanceCompensation wc) {
  const EnclosedMatrix K = LawGainMatrix(g, GainsRadius(g), wc);
  const EnclosedMatrix B0inv = EnclosedInverse(B_model);
  if (B0inv.mid.size() == 0)
    throw std::domain_error("the sampled loop: B_model cannot be inverted in double precision");
  return Multiply(B0inv, K);
}

}  // namespace internal

EnclosedMatrix EnclosedSampledLoopMatrix(const Plant& plant, const PhysicalGains& g,
                                         DisturbanceCompensation wc, const SampledLoop& loop,
                                         const SampledLoopRange& range) {
  // The Van Loan matrices are formed in double (K·h, −h/T: at most two roundings an entry):
  // their exact values (and those of the range) lie within VanLoanRadius, which the box
  // covers.
  const auto exp = [](const Eigen::Ref<const MatrixXd>& X, const MatrixXd& X_rad) {
    return EnclosedExp(X, X_rad);
  };
  if (!HasFriction(range)) return AssembleSampledLoop(plant, g, wc, loop, range, exp);
  // The observer's rows as without friction (the lag range's closed form from 0 is not
  // needed: FrictionPlantRows asks for lags > 0 and rewrites the plant's rows).
  SampledLoopRange rest = range;
  rest.friction_lo.resize(0);
  rest.friction_hi.resize(0);
  EnclosedMatrix Ad = AssembleSampledLoop(plant, g, wc, loop, rest, exp);
  FrictionPlantRows(plant, g, wc, loop, range, Ad);
  return Ad;
}

TaylorBox SampledLoopOmegaModel(const Plant& plant, const ScaledGains& g,
                                DisturbanceCompensation wc, const SampledLoop& loop,
                                const SampledCell& omega) {
  CheckCell(omega, "omega");
  CheckLoop(plant, ToPhysical(g), loop.period);
  const int n = plant.n();
  const double h = loop.period;
  LoopPieces<TaylorBox> p;
  // The lag axes do not depend on ω.
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix4d X = LagAxisVanLoan(plant.T[i], h);
    p.lag.push_back(TaylorBox::Constant(
        EnclosedExp(X, RoundingGamma(2.0) * X.cwiseAbs(), omega.value_precision)));
  }
  p.h = TaylorBox::Constant({h * MatrixXd::Identity(n, n), MatrixXd::Zero(n, n)});
  // The observer with K_i = K̄_i ω^i: h·[A_o L e2; 0 0 0](ω) = ω·S Z S⁻¹ with
  // Z = h·[A_o L e2; 0 0 0](ω = 1) and S = diag(1, ω, ω², 1, ω²), so its exponential is
  // S exp(ωZ) S⁻¹ (ZOH); Euler's I + ω S Z S⁻¹ likewise.
  std::vector<ScalarModel> s, sinv;
  for (const int e : {0, 1, 2, 0, 2}) {
    s.push_back(PowerModel(omega, e));
    sinv.push_back(PowerModel(omega, -e));
  }
  const TaylorBox S = DiagonalModel(s), Sinv = DiagonalModel(sinv);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 5, 5> Z = ObserverVanLoan(g.k1[i], g.k2[i], g.k3[i], h);
    const MatrixXd Z_rad = RoundingGamma(2.0) * Z.cwiseAbs();
    TaylorBox E;
    if (loop.observer == ObserverDiscretization::kZeroOrderHold) {
      E = SemigroupExp(Z, Z_rad, omega.center, omega.half_width, omega.value_precision);
    } else {
      E = Combination({{Z, PowerModel(omega, 1)}}, 5, 5);
      E.c0.rad += Z_rad * (omega.center * (1.0 + RoundingGamma(1.0)));
      E.c1.rad += Z_rad * (omega.half_width * (1.0 + RoundingGamma(1.0)));
      E.c0.mid.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity();
      E.c0.rad += RoundingGamma(1.0) * E.c0.mid.cwiseAbs();
    }
    p.observer.push_back(Multiply(Multiply(S, E), Sinv));
  }
  // Kp = K̄p (κω)², Kd = K̄d κω.
  std::vector<ScalarModel> Kp, Kd;
  for (int i = 0; i < n; ++i) {
    Kp.push_back(Scaled(Scaled(Scaled(PowerModel(omega, 2), g.kappa), g.kappa), g.kp[i]));
    Kd.push_back(Scaled(Scaled(PowerModel(omega, 1), g.kappa), g.kd[i]));
  }
  p.K = LawModel(Kp, Kd, wc);
  return AssemblePieces(plant, p, loop.delay);
}

TaylorBox SampledLoopPeriodModel(const Plant& plant, const PhysicalGains& g,
                                 DisturbanceCompensation wc, const SampledLoop& loop,
                                 const SampledCell& period) {
  CheckCell(period, "period");
  CheckLoop(plant, g, period.center);
  const int n = plant.n();
  const double h0 = period.center, r = period.half_width;
  const PhysicalGains grad = GainsRadius(g);
  LoopPieces<TaylorBox> p;
  // Each Van Loan matrix is h·Z with Z fixed: exp((h0 + t r)Z) by the semigroup.
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix4d Z = LagAxisVanLoan(plant.T[i], 1.0);  // 1/T: one rounding
    p.lag.push_back(SemigroupExp(Z, RoundingGamma(1.0) * Z.cwiseAbs(), h0, r,
                                 period.value_precision));
  }
  p.h = Combination({{MatrixXd::Identity(n, n), PowerModel(period, 1)}}, n, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix<double, 5, 5> Z = ObserverVanLoan(g.K1[i], g.K2[i], g.K3[i], 1.0);
    MatrixXd Z_rad = MatrixXd::Zero(5, 5);  // the gains' radius in their places
    Z_rad.col(0).head<3>() << grad.K1[i], grad.K2[i], grad.K3[i];
    Z_rad.col(3).head<3>() = Z_rad.col(0).head<3>();
    if (loop.observer == ObserverDiscretization::kZeroOrderHold) {
      p.observer.push_back(SemigroupExp(Z, Z_rad, h0, r, period.value_precision));
    } else {  // I + hZ
      TaylorBox E = Combination({{Z, PowerModel(period, 1)}}, 5, 5);
      E.c0.rad += Z_rad * (h0 * (1.0 + RoundingGamma(1.0)));
      E.c1.rad += Z_rad * (r * (1.0 + RoundingGamma(1.0)));
      E.c0.mid.topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity();
      E.c0.rad += RoundingGamma(1.0) * E.c0.mid.cwiseAbs();
      p.observer.push_back(E);
    }
  }
  const ScalarModel one = PowerModel({1.0, 0.0}, 0);
  std::vector<ScalarModel> Kp, Kd;
  for (int i = 0; i < n; ++i) {
    Kp.push_back(Scaled(one, g.Kp[i]));
    Kd.push_back(Scaled(one, g.Kd[i]));
    Kp.back().c0_rad += grad.Kp[i] * kRadiusInflation;
    Kd.back().c0_rad += grad.Kd[i] * kRadiusInflation;
  }
  p.K = LawModel(Kp, Kd, wc);
  return AssemblePieces(plant, p, loop.delay);
}

// The lag axis's map over every lag of [0, T_hi], T_hi ≤ h/16, as a model in T = Tm + t·Tm
// (Tm = T_hi/2, index `param`): with e = e^{−h/T} ∈ [0, e_hi] (e_hi ≤ e^{−16}) and the closed
// form of LagAxisFromZero,
//   q = T − Te,  h − q,  T(h − q) = Th − T² + T²e,  h²/2 − Th + Tq = h²/2 − Th + T² − T²e,
// and T² = Tm² + 2t Tm² + t² Tm²: the linear parts exactly, t²Tm² and the e terms in R.
MultiTaylor LagAxisNearZeroModel(double T_hi, double h, int param) {
  const double Tm = 0.5 * T_hi;
  const double e_hi = std::exp(-(h / T_hi) * (1.0 - RoundingGamma(1.0))) * (1.0 + RoundingGamma(2.0));
  MultiTaylor m;
  m.c0 = EnclosedMatrix::Exact(MatrixXd::Identity(4, 4));
  m.c0.mid(0, 1) = h;
  m.c1.assign(static_cast<std::size_t>(param) + 1, EnclosedMatrix::Exact(MatrixXd::Zero(4, 4)));
  EnclosedMatrix& c1 = m.c1[static_cast<std::size_t>(param)];
  m.R = EnclosedMatrix::Exact(MatrixXd::Zero(4, 4));
  // entry (r, c): value c0 + t·c1, remainder radius R; each with the rounding of a few
  // operations on terms of at most `scale`.
  const auto set = [&](int r, int c, double v0, double v1, double rem, double scale) {
    m.c0.mid(r, c) = v0;
    m.c0.rad(r, c) = RoundingGamma(4.0) * scale;
    c1.mid(r, c) = v1;
    c1.rad(r, c) = RoundingGamma(4.0) * scale;
    m.R.rad(r, c) = rem * kRadiusInflation;
  };
  const double T2 = Tm * Tm;
  set(2, 2, 0.5 * e_hi, 0.0, 0.5 * e_hi, 1.0);
  set(2, 3, 1.0 - 0.5 * e_hi, 0.0, 0.5 * e_hi, 1.0);
  set(1, 2, Tm, Tm, T_hi * e_hi, T_hi);
  set(1, 3, h - Tm, -Tm, T_hi * e_hi, h);
  set(0, 2, Tm * h - T2, Tm * h - 2.0 * T2, T2 + T_hi * T_hi * e_hi, T_hi * h);
  set(0, 3, 0.5 * h * h - Tm * h + T2, -Tm * h + 2.0 * T2, T2 + T_hi * T_hi * e_hi, h * h);
  m.c0.rad(0, 1) = RoundingGamma(1.0) * h;
  return m;
}

namespace internal {

// The lag models a box's law keeps (SampledBoxLaw::lags).
constexpr std::size_t kKeptLagModels = 4096;

SampledBoxLaw SampledLoopBoxLaw(const PhysicalGains& g, DisturbanceCompensation wc,
                                const SampledLoop& loop) {
  const int n = g.n();
  for (const Eigen::VectorXd* v : {&g.Kp, &g.Kd, &g.K1, &g.K2, &g.K3})
    CheckVectorSize(*v, n, "gains");
  if (!(loop.period > 0.0) || !std::isfinite(loop.period))
    Fail("period", Num(loop.period), "a positive sample period [s]");
  LoopPieces<EnclosedMatrix> e;
  LawPieces(
      g, GainsRadius(g), wc, loop, 0.0,
      [](const Eigen::Ref<const MatrixXd>& X, const MatrixXd& X_rad) {
        return EnclosedExp(X, X_rad);
      },
      e);
  return {std::move(e.observer), std::move(e.h), std::move(e.K), {}, {}};
}

MultiTaylor SampledLoopBoxModel(const SampledBoxCell& cell, const PhysicalGains& g,
                                DisturbanceCompensation wc, const SampledLoop& loop) {
  return SampledLoopBoxModel(cell, SampledLoopBoxLaw(g, wc, loop), loop);
}

MultiTaylor SampledLoopBoxModel(const SampledBoxCell& cell, const SampledBoxLaw& law,
                                const SampledLoop& loop) {
  const int n = static_cast<int>(cell.B_ref.rows());
  const double h = loop.period;
  const int k = cell.s_common ? 1 : n;
  CheckSizeOf(cell.B_model, n, "cell.B_model", "cell.B_ref");
  CheckVectorSize(cell.s_lo, n, "cell.s_lo");
  CheckVectorSize(cell.s_hi, n, "cell.s_hi");
  CheckVectorSize(cell.T_lo, n, "cell.T_lo");
  CheckVectorSize(cell.T_hi, n, "cell.T_hi");
  if (static_cast<int>(law.observer.size()) != n)
    Fail("law.observer", std::to_string(law.observer.size()) + " axes",
         std::to_string(n) + " axes (the cell's)");
  Plant plant;
  plant.B = cell.B_ref;
  plant.B_model = cell.B_model;
  plant.T = cell.T_hi;
  // The law and the observer: constant over the cell (the gains' own rounding enclosed).
  LoopPieces<MultiTaylor> p;
  for (const EnclosedMatrix& o : law.observer) p.observer.push_back(MultiTaylor::Constant(o));
  p.h = MultiTaylor::Constant(law.h);
  p.K = MultiTaylor::Constant(law.K);
  for (int i = 0; i < n; ++i) {
    const double lo = cell.T_lo[i], hi = cell.T_hi[i];
    CheckLagRange(lo, hi, "cell");
    if (lo == 0.0 && hi > 0.0 && hi <= h / 16.0) {
      p.lag.push_back(LagAxisNearZeroModel(hi, h, k + i));
    } else if (lo == 0.0) {
      p.lag.push_back(MultiTaylor::Constant(LagAxisFromZero(hi, h)));
    } else if (lo == hi) {
      const Eigen::Matrix4d X = LagAxisVanLoan(lo, h);
      p.lag.push_back(MultiTaylor::Constant(EnclosedExp(X, RoundingGamma(2.0) * X.cwiseAbs())));
    } else {
      const std::tuple<double, double, int> key{lo, hi, k + i};
      auto it = law.lags.find(key);
      if (it == law.lags.end()) {
        if (law.lags.size() >= kKeptLagModels) law.lags.clear();
        it = law.lags.emplace(key, LagAxisModel(lo, hi, h, k + i)).first;
      }
      p.lag.push_back(it->second);
    }
  }
  // B = diag(s)·B_ref, s = sc + t·r (one t, or one per axis): affine, exact in t.
  MultiTaylor B;
  const Eigen::VectorXd sc = 0.5 * (cell.s_lo + cell.s_hi);
  const Eigen::VectorXd r =
      ((cell.s_hi - sc).cwiseMax(sc - cell.s_lo) * (1.0 + 4.0 * RoundingGamma(1.0))).array() +
      std::numeric_limits<double>::denorm_min();
  const MatrixXd B0 = sc.asDiagonal() * cell.B_ref;
  B.c0 = {B0, RoundingGamma(1.0) * B0.cwiseAbs()};
  for (int j = 0; j < k; ++j) {
    MatrixXd D = MatrixXd::Zero(n, n);
    if (cell.s_common) D = r[0] * cell.B_ref;
    else D.row(j) = r[j] * cell.B_ref.row(j);
    B.c1.push_back({D, RoundingGamma(1.0) * D.cwiseAbs()});
  }
  B.R = EnclosedMatrix::Exact(MatrixXd::Zero(n, n));
  p.Bv = B;
  return AssemblePieces(plant, p, loop.delay);
}

}  // namespace internal

SampledStability AnalyzeSampledStability(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const SampledLoop& loop) {
  const EnclosedMatrix Ad = EnclosedSampledLoopMatrix(plant, gains, wc, loop);
  SampledStability out;
  out.spectral_radius = Eigenvalues(Ad.mid).cwiseAbs().maxCoeff();
  out.verdict = VerifySchur(Ad).decision;
  return out;
}

namespace {
// The stable set of a one-parameter family of one-step maps: a scan of ρ, then every
// interval re-decided and its ends bracketed by VerifySchur.
// `matrix(x, enclosed)` is A_d at x: its midpoint (enclosed = false) or its box.
template <class MatrixAt>
IntervalSet VerifiedSchurSet(const MatrixAt& matrix, const LogScanOptions& options) {
  IntervalSet set = FindIntervalsLog(
      [&](double x) { return Eigenvalues(matrix(x, false).mid).cwiseAbs().maxCoeff() < 1.0; },
      options);
  VerifyIntervals(
      set, [&](double x) { return AsVerified(VerifySchur(matrix(x, true))); },
      options.relative_tolerance);
  return set;
}
}  // namespace

IntervalSet SampledStableOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                        DisturbanceCompensation wc, const SampledLoop& loop,
                                        const LogScanOptions& options) {
  if (const std::string e = options.Validate(); !e.empty()) throw std::invalid_argument(e);
  ScaledGains g = gains;
  // Below ωh ≈ 1e-6 the observer's eigenvalues e^(−λωh) lie within rounding of 1 and no
  // verdict is possible: the scan starts at max(lo, kMinOmegaPeriod/h).
  LogScanOptions scan = options;
  scan.lo = std::min(std::max(options.lo, kMinOmegaPeriod / loop.period), options.hi / 2);
  IntervalSet set = VerifiedSchurSet(
      [&](double w, bool enclosed) {
        g.omega = w;
        return enclosed ? EnclosedSampledLoopMatrix(plant, ToPhysical(g), wc, loop)
                        : EnclosedMatrix::Exact(SampledLoopMatrix(plant, ToPhysical(g), wc, loop));
      },
      scan);
  internal::CoverSampledSet(set, [&](const SampledCell& cell) {
    return SampledLoopOmegaModel(plant, gains, wc, loop, cell);
  });
  return set;
}

std::string_view ToString(SamplePeriodLimit::Status s) {
  // In declaration order: kFound, kStableThroughout, kUnstableAtSmallest, kUndecided.
  return NameByIndex(
      s, {"found", "stable_throughout_range", "unstable_at_smallest_period", "undecided"});
}

SamplePeriodLimit MaxStableSamplePeriod(const Plant& plant, const PhysicalGains& gains,
                                        DisturbanceCompensation wc, ObserverDiscretization observer,
                                        bool delay) {
  SamplePeriodLimit out;
  const double rate = std::max(gains.K1.maxCoeff(), plant.T.cwiseInverse().maxCoeff());
  LogScanOptions scan;
  scan.lo = out.range_lo = 1e-4 / rate;
  scan.hi = out.range_hi = 1e2 / rate;
  scan.relative_tolerance = 1e-8;
  out.intervals = VerifiedSchurSet(
      [&](double h, bool enclosed) {
        const SampledLoop loop{h, observer, delay};
        return enclosed ? EnclosedSampledLoopMatrix(plant, gains, wc, loop)
                        : EnclosedMatrix::Exact(SampledLoopMatrix(plant, gains, wc, loop));
      },
      scan);
  const SampledLoop loop{out.range_lo, observer, delay};
  internal::CoverSampledSet(out.intervals, [&](const SampledCell& cell) {
    return SampledLoopPeriodModel(plant, gains, wc, loop, cell);
  });
  if (out.intervals.empty() || !out.intervals.intervals.front().lo_at_range_start) {
    out.status = SamplePeriodLimit::Status::kUnstableAtSmallest;
    return out;
  }
  const Interval& first = out.intervals.intervals.front();
  if (!first.hi) {
    out.status = SamplePeriodLimit::Status::kStableThroughout;
    out.interior_proved = !first.interior.empty() && first.interior_from <= first.lo;
    out.period = scan.hi;
    return out;
  }
  out.period = *first.hi;
  out.interior_proved = !first.interior.empty() && first.interior_from <= first.lo;
  out.status =
      first.verified ? SamplePeriodLimit::Status::kFound : SamplePeriodLimit::Status::kUndecided;
  return out;
}

SteinCertificate SolveSteinCertificate(const Eigen::Ref<const MatrixXd>& Ad) {
  internal::CheckSquare(Ad, "Ad");
  return SolveSteinCertificate(EnclosedMatrix::Exact(Ad));
}

SteinCertificate SolveSteinCertificate(const EnclosedMatrix& box) {
  internal::CheckSquare(box.mid, "Ad");
  internal::CheckSizeOf(box.rad, box.mid.rows(), "Ad.rad", "Ad");
  const MatrixXd& Ad = box.mid;
  SteinCertificate out;
  const Eigen::Index N = Ad.rows();
  // In balanced coordinates Ab = D⁻¹ A_d D (D powers of 2, exact): the states' scales span
  // decades (x1 … ẑ3 ~ ω² x1), and Q = I there weighs them alike. V = ξᵀPξ with
  // P = D⁻¹ P_b D⁻¹ in the original coordinates; V's decay is the same in both.
  Eigen::VectorXd d;
  const MatrixXd Ab = Balance(Ad, &d);
  MatrixXd Pb;
  try {
    const LyapunovSolution s = SolveDiscreteLyapunov(Ab, MatrixXd::Identity(N, N));
    Pb = 0.5 * (s.P + s.P.transpose());
  } catch (const std::invalid_argument&) {
    return out;  // an eigenvalue on or near the unit circle: no usable solution
  }
  if (!Pb.allFinite()) return out;
  const Eigen::VectorXd dinv = d.cwiseInverse();
  out.P = dinv.asDiagonal() * Pb * dinv.asDiagonal();
  out.relative_residual =
      (Ad.transpose() * out.P * Ad - out.P + MatrixXd(dinv.cwiseAbs2().asDiagonal())).norm() /
      dinv.cwiseAbs2().norm();
  if (!VerifiedPositiveDefinite(Pb)) return out;
  // The box in balanced coordinates: D⁻¹ rad D (exact).
  const EnclosedMatrix boxb{Ab, d.cwiseInverse().asDiagonal() * box.rad * d.asDiagonal()};
  const std::optional<double> c = VerifiedSteinDecreaseLambdaMin(Pb, boxb);
  if (!c) return out;
  const double lmax = VerifiedLambdaMaxUpperBound(Pb);
  out.certified = true;
  out.margin = std::min(1.0, *c / lmax);
  out.decay_per_sample = std::sqrt(1.0 - out.margin);
  return out;
}

}  // namespace adrcert
