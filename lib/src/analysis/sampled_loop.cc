#include "adrcert/analysis/sampled_loop.h"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "adrcert/model/fields.h"
#include "adrcert/numerics/enclosed_exp.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "check.h"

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

// The per-axis discretizations and the assembly of A_d, for a box of exponentials
// (EnclosedExp, given each Van Loan matrix and its input radius) or midpoints only
// (BalancedExp, radius zero). `range` widens the gains and the period to a box.
template <class Exp>
EnclosedMatrix AssembleSampledLoop(const Plant& plant, const PhysicalGains& g,
                                   DisturbanceCompensation wc, const SampledLoop& loop,
                                   const SampledLoopRange& range, const Exp& exp_box) {
  const int n = plant.n();
  internal::CheckSizeOf(plant.B_model, n, "plant.B_model", "plant.B");
  internal::CheckVectorSize(plant.T, n, "plant.T");
  for (const Eigen::VectorXd* v : {&g.Kp, &g.Kd, &g.K1, &g.K2, &g.K3})
    internal::CheckVectorSize(*v, n, "gains");
  if (!(loop.period > 0.0) || !std::isfinite(loop.period))
    internal::Fail("period", internal::Num(loop.period), "a positive sample period [s]");
  const double h = loop.period;
  if (range.gains_rad.n() != 0)
    for (const Eigen::VectorXd* v : {&range.gains_rad.Kp, &range.gains_rad.Kd,
                                     &range.gains_rad.K1, &range.gains_rad.K2, &range.gains_rad.K3})
      internal::CheckVectorSize(*v, n, "range.gains_rad");
  if (!(range.period_rad >= 0.0 && range.period_rad < h))
    internal::Fail("range.period_rad", internal::Num(range.period_rad),
                   "a radius in [0, period)");
  const double h_rad = range.period_rad;
  const auto grad = [&](const Eigen::VectorXd& v, int i) {
    return range.gains_rad.n() != 0 ? std::abs(v[i]) : 0.0;
  };
  const int N = loop.delay ? 7 * n : 6 * n;
  EnclosedMatrix Ad{MatrixXd::Zero(N, N), MatrixXd::Zero(N, N)};
  // The lag axes: diag(e_rc) of the per-axis maps, then the plant's blocks B·diag(e).
  std::array<std::array<EnclosedMatrix, 4>, 3> e;  // e[r][c]: n×n diagonal, row r, column c
  for (auto& row : e)
    for (EnclosedMatrix& m : row) m = EnclosedMatrix::Exact(MatrixXd::Zero(n, n));
  for (int i = 0; i < n; ++i) {
    const Eigen::Matrix4d X = LagAxisVanLoan(plant.T[i], h);
    const EnclosedMatrix E = exp_box(X, VanLoanRadius(X, Eigen::Matrix4d::Zero().eval(), h, h_rad));
    for (int r = 0; r < 3; ++r)
      for (int c = 2; c < 4; ++c) {
        e[r][c].mid(i, i) = E.mid(r, c);
        e[r][c].rad(i, i) = E.rad(r, c);
      }
  }
  const EnclosedMatrix B = EnclosedMatrix::Exact(plant.B);
  const EnclosedMatrix I = EnclosedMatrix::Exact(MatrixXd::Identity(n, n));
  SetBlock(Ad, 0, 0, I);
  // h·1: exact, but for the range of periods.
  SetBlock(Ad, 0, n,
           EnclosedMatrix{h * MatrixXd::Identity(n, n), h_rad * MatrixXd::Identity(n, n)});
  SetBlock(Ad, n, n, I);
  SetBlock(Ad, 0, 2 * n, Multiply(B, e[0][2]));
  SetBlock(Ad, n, 2 * n, Multiply(B, e[1][2]));
  SetBlock(Ad, 2 * n, 2 * n, e[2][2]);
  // Bdp: the held input's column blocks.
  EnclosedMatrix Bdp{MatrixXd::Zero(3 * n, n), MatrixXd::Zero(3 * n, n)};
  {
    const EnclosedMatrix b0 = Multiply(B, e[0][3]), b1 = Multiply(B, e[1][3]);
    Bdp.mid << b0.mid, b1.mid, e[2][3].mid;
    Bdp.rad << b0.rad, b1.rad, e[2][3].rad;
  }
  // Observer blocks on [ẑ1; ẑ2; ẑ3] (block r, axis i at r·n + i).
  EnclosedMatrix Phi{MatrixXd::Zero(3 * n, 3 * n), MatrixXd::Zero(3 * n, 3 * n)};
  EnclosedMatrix Gy{MatrixXd::Zero(3 * n, n), MatrixXd::Zero(3 * n, n)}, Gw = Gy;
  for (int i = 0; i < n; ++i) {
    EnclosedMatrix E;
    const Eigen::Matrix<double, 5, 5> X = ObserverVanLoan(g.K1[i], g.K2[i], g.K3[i], h);
    // The gains' radii in the places of ObserverVanLoan's gains (before the factor h).
    Eigen::Matrix<double, 5, 5> Xg = Eigen::Matrix<double, 5, 5>::Zero();
    Xg.col(0).head<3>() << grad(range.gains_rad.K1, i), grad(range.gains_rad.K2, i),
        grad(range.gains_rad.K3, i);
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
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        Phi.mid(r * n + i, c * n + i) = E.mid(r, c);
        Phi.rad(r * n + i, c * n + i) = E.rad(r, c);
      }
      Gy.mid(r * n + i, i) = E.mid(r, 3);
      Gy.rad(r * n + i, i) = E.rad(r, 3);
      Gw.mid(r * n + i, i) = E.mid(r, 4);
      Gw.rad(r * n + i, i) = E.rad(r, 4);
    }
  }
  // v = B0⁻¹ K ẑ, K = [−Kp −Kd −c I]: F = B0⁻¹K, and B0 F = K exactly.
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd Kmat(n, 3 * n);
  Kmat << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -c * MatrixXd::Identity(n, n);
  EnclosedMatrix K = EnclosedMatrix::Exact(Kmat);
  if (range.gains_rad.n() != 0) {
    K.rad.setZero();
    K.rad.leftCols(n).diagonal() = range.gains_rad.Kp.cwiseAbs();
    K.rad.middleCols(n, n).diagonal() = range.gains_rad.Kd.cwiseAbs();
  }
  const EnclosedMatrix B0inv = EnclosedInverse(plant.B_model);
  if (B0inv.mid.size() == 0)
    throw std::domain_error("the sampled loop: B_model cannot be inverted in double precision");
  const EnclosedMatrix F = Multiply(B0inv, K);
  SetBlock(Ad, 3 * n, 0, Gy);  // y = x1
  if (loop.delay) {   // a = v_prev; v_prev⁺ = F ẑ
    SetBlock(Ad, 3 * n, 3 * n, Phi);
    SetBlock(Ad, 0, 6 * n, Bdp);
    SetBlock(Ad, 3 * n, 6 * n, Multiply(Gw, EnclosedMatrix::Exact(plant.B_model)));
    SetBlock(Ad, 6 * n, 3 * n, F);
  } else {  // a = F ẑ: the observer's Γw B0 F = Γw K
    SetBlock(Ad, 0, 3 * n, Multiply(Bdp, F));
    SetBlock(Ad, 3 * n, 3 * n, Add(Phi, Multiply(Gw, K)));
  }
  return Ad;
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

EnclosedMatrix EnclosedSampledLoopMatrix(const Plant& plant, const PhysicalGains& g,
                                         DisturbanceCompensation wc, const SampledLoop& loop,
                                         const SampledLoopRange& range) {
  // The Van Loan matrices are formed in double (K·h, −h/T: at most two roundings an entry):
  // their exact values (and those of the range) lie within VanLoanRadius, which the box
  // covers.
  return AssembleSampledLoop(plant, g, wc, loop, range,
                             [](const Eigen::Ref<const MatrixXd>& X, const MatrixXd& X_rad) {
                               return EnclosedExp(X, X_rad);
                             });
}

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
  return VerifiedSchurSet(
      [&](double w, bool enclosed) {
        g.omega = w;
        return enclosed ? EnclosedSampledLoopMatrix(plant, ToPhysical(g), wc, loop)
                        : EnclosedMatrix::Exact(SampledLoopMatrix(plant, ToPhysical(g), wc, loop));
      },
      scan);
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
  if (out.intervals.empty() || !out.intervals.intervals.front().lo_at_range_start) {
    out.status = SamplePeriodLimit::Status::kUnstableAtSmallest;
    return out;
  }
  const Interval& first = out.intervals.intervals.front();
  if (!first.hi) {
    out.status = SamplePeriodLimit::Status::kStableThroughout;
    out.period = scan.hi;
    return out;
  }
  out.period = *first.hi;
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
