#include "adrcert/analysis/sampled_loop.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/model/fields.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "check.h"

namespace adrcert {

using Eigen::MatrixXd;

DiscreteObserver DiscretizeObserver(double K1, double K2, double K3, double h,
                                    ObserverDiscretization method) {
  Eigen::Matrix3d Ao;
  Ao << -K1, 1, 0, -K2, 0, 1, -K3, 0, 0;
  const Eigen::Vector3d L(K1, K2, K3), Ew(0, 1, 0);
  DiscreteObserver o;
  if (method == ObserverDiscretization::kForwardEuler) {
    o.Phi = Eigen::Matrix3d::Identity() + h * Ao;
    o.Gy = h * L;
    o.Gw = h * Ew;
    return o;
  }
  // Exact zero-order hold: exp([Ao L Ew; 0 0 0]·h) (Van Loan, IEEE TAC 23, 1978).
  Eigen::Matrix<double, 5, 5> M = Eigen::Matrix<double, 5, 5>::Zero();
  M.block<3, 3>(0, 0) = Ao;
  M.col(3).head<3>() = L;
  M.col(4).head<3>() = Ew;
  const Eigen::Matrix<double, 5, 5> E = (M * h).exp();
  o.Phi = E.block<3, 3>(0, 0);
  o.Gy = E.col(3).head<3>();
  o.Gw = E.col(4).head<3>();
  return o;
}

MatrixXd SampledLoopMatrix(const Plant& plant, const PhysicalGains& g, DisturbanceCompensation wc,
                           const SampledLoop& loop) {
  const int n = plant.n();
  internal::CheckSizeOf(plant.B_model, n, "plant.B_model", "plant.B");
  internal::CheckVectorSize(plant.T, n, "plant.T");
  for (const Eigen::VectorXd* v : {&g.Kp, &g.Kd, &g.K1, &g.K2, &g.K3})
    internal::CheckVectorSize(*v, n, "gains");
  if (!(loop.period > 0.0) || !std::isfinite(loop.period))
    internal::Fail("period", internal::Num(loop.period), "a positive sample period [s]");
  const double h = loop.period;
  // Plant [x1 x2 u]' = A_p [x1 x2 u] + B_p a, held a: exp([A_p B_p; 0 0]·h).
  MatrixXd Mp = MatrixXd::Zero(4 * n, 4 * n);
  Mp.block(0, n, n, n).setIdentity();
  Mp.block(n, 2 * n, n, n) = plant.B;
  for (int i = 0; i < n; ++i) {
    Mp(2 * n + i, 2 * n + i) = -1.0 / plant.T[i];
    Mp(2 * n + i, 3 * n + i) = 1.0 / plant.T[i];
  }
  const MatrixXd Ep = (Mp * h).exp();
  const MatrixXd Adp = Ep.topLeftCorner(3 * n, 3 * n), Bdp = Ep.topRightCorner(3 * n, n);
  // Observer blocks on [ẑ1; ẑ2; ẑ3] (block r, axis i at r·n + i).
  MatrixXd Phi = MatrixXd::Zero(3 * n, 3 * n), Gy = MatrixXd::Zero(3 * n, n),
           Gw = MatrixXd::Zero(3 * n, n);
  for (int i = 0; i < n; ++i) {
    const DiscreteObserver o = DiscretizeObserver(g.K1[i], g.K2[i], g.K3[i], h, loop.observer);
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) Phi(r * n + i, c * n + i) = o.Phi(r, c);
      Gy(r * n + i, i) = o.Gy[r];
      Gw(r * n + i, i) = o.Gw[r];
    }
  }
  // v = B0⁻¹(−Kp ẑ1 − Kd ẑ2 − c ẑ3) = F ẑ.
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd K(n, 3 * n);
  K << -MatrixXd(g.Kp.asDiagonal()), -MatrixXd(g.Kd.asDiagonal()), -c * MatrixXd::Identity(n, n);
  const MatrixXd F = plant.B_model.partialPivLu().solve(K);
  const MatrixXd GwB0 = Gw * plant.B_model;
  const int N = loop.delay ? 7 * n : 6 * n;
  MatrixXd Ad = MatrixXd::Zero(N, N);
  Ad.topLeftCorner(3 * n, 3 * n) = Adp;
  Ad.block(3 * n, 0, 3 * n, n) = Gy;  // y = x1
  Ad.block(3 * n, 3 * n, 3 * n, 3 * n) = Phi;
  if (loop.delay) {  // a = v_prev; v_prev⁺ = F ẑ
    Ad.block(0, 6 * n, 3 * n, n) = Bdp;
    Ad.block(3 * n, 6 * n, 3 * n, n) = GwB0;
    Ad.block(6 * n, 3 * n, n, 3 * n) = F;
  } else {  // a = F ẑ
    Ad.block(0, 3 * n, 3 * n, 3 * n) = Bdp * F;
    Ad.block(3 * n, 3 * n, 3 * n, 3 * n) += GwB0 * F;
  }
  return Ad;
}

SampledStability AnalyzeSampledStability(const Plant& plant, const PhysicalGains& gains,
                                         DisturbanceCompensation wc, const SampledLoop& loop) {
  const MatrixXd Ad = SampledLoopMatrix(plant, gains, wc, loop);
  SampledStability out;
  out.spectral_radius = Eigenvalues(Ad).cwiseAbs().maxCoeff();
  out.verdict = VerifySchur(Ad).decision;
  return out;
}

namespace {
// The stable set of a one-parameter family of one-step maps: a scan of ρ, then every
// interval re-decided and its ends bracketed by VerifySchur.
template <class MatrixAt>
IntervalSet VerifiedSchurSet(const MatrixAt& matrix, const LogScanOptions& options) {
  IntervalSet set = FindIntervalsLog(
      [&](double x) { return Eigenvalues(matrix(x)).cwiseAbs().maxCoeff() < 1.0; }, options);
  VerifyIntervals(
      set, [&](double x) { return AsVerified(VerifySchur(matrix(x))); },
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
      [&](double w) {
        g.omega = w;
        return SampledLoopMatrix(plant, ToPhysical(g), wc, loop);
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
      [&](double h) {
        return SampledLoopMatrix(plant, gains, wc, SampledLoop{h, observer, delay});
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
  const std::optional<double> c = VerifiedSteinDecreaseLambdaMin(Pb, Ab);
  if (!c) return out;
  const double lmax = VerifiedLambdaMaxUpperBound(Pb);
  out.certified = true;
  out.margin = std::min(1.0, *c / lmax);
  out.decay_per_sample = std::sqrt(1.0 - out.margin);
  return out;
}

}  // namespace adrcert
