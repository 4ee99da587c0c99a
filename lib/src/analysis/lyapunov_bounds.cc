#include "adrcert/analysis/lyapunov_bounds.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"
#include "numerics/subplex.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;

double Norm2(const MatrixXd& M) {
  if (M.size() == 0) return 0.0;
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(M * M.transpose(), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(es.eigenvalues().maxCoeff(), 0.0));
}

}  // namespace

// docs/theory.md §8 (x2' from the e2 row of the error dynamics, ẑ2' with v substituted).
SignalDerivativeMaps DerivativeMaps(const Plant& plant, const PhysicalGains& p) {
  const int n = plant.n(), N = 6 * n;
  const MatrixXd I = MatrixXd::Identity(n, n), Z = MatrixXd::Zero(n, n);
  auto D = [](const VectorXd& v) { return MatrixXd(v.asDiagonal()); };
  SignalDerivativeMaps L{MatrixXd(n, N), MatrixXd(n, N), MatrixXd(n, N), MatrixXd(n, N),
                         MatrixXd(n, N)};
  L.x1 << Z, -I, Z, Z, Z, Z;
  L.x2 << D(p.Kp), D(p.Kd), D(p.Kp), D(p.Kd), I, -plant.B;
  L.z1 << Z, -I, D(p.K1), -I, Z, Z;
  L.z2 << D(p.Kp), D(p.Kd), D(p.Kp + p.K2), D(p.Kd), Z, Z;
  L.u << Z, Z, Z, Z, Z, D(plant.T.cwiseInverse());
  return L;
}

namespace {

// The parts of ComputeLyapunovBounds that do not depend on P (docs/theory.md §8): the
// derivative maps' scaled norms, ‖B⁻¹‖, A_s. Built once where many P are evaluated at one
// (plant, gains) (the bound tuning below); the same operations in the same order as one call.
class BoundsEvaluator {
 public:
  BoundsEvaluator(const Plant& plant, const ScaledGains& g, const BoundInputs& in)
      : g_(g), in_(in), n_(plant.n()) {
    internal::CheckGainsMatchPlant(g.n(), n_);
    const PhysicalGains p = ToPhysical(g);
    const SignalDerivativeMaps L = DerivativeMaps(plant, p);
    const VectorXd Sinv = ErrorScalingDiagonal(n_, g.omega, g.kappa).cwiseInverse();
    auto scaled = [&](const MatrixXd& L) { return Norm2(L * Sinv.asDiagonal()); };
    nx1_ = scaled(L.x1);
    nx2_ = scaled(L.x2);
    nz1_ = scaled(L.z1);
    nz2_ = scaled(L.z2);
    nu_ = scaled(L.u);
    binv_ = Norm2(plant.B.inverse());
    As_ = ScaledErrorDynamicsMatrix(plant, g);
  }

  LyapunovBounds operator()(const MatrixXd& Pc, const MatrixXd& Po, double gamma,
                            BoundRigor rigor) const;

 private:
  const ScaledGains& g_;
  const BoundInputs& in_;
  int n_;
  double nx1_ = 0.0, nx2_ = 0.0, nz1_ = 0.0, nz2_ = 0.0, nu_ = 0.0, binv_ = 0.0;
  MatrixXd As_;
};

LyapunovBounds BoundsEvaluator::operator()(const MatrixXd& Pc, const MatrixXd& Po, double gamma,
                                           BoundRigor rigor) const {
  const int n = n_, N = 6 * n;
  internal::CheckMatrixSize(Pc, 2 * n, 2 * n, "Pc");
  internal::CheckMatrixSize(Po, 3 * n, 3 * n, "Po");
  const double w = g_.omega;
  const BoundInputs& in = in_;
  const double nx1 = nx1_, nx2 = nx2_, nz1 = nz1_, nz2 = nz2_, nu = nu_;
  const DerivativeBounds& d = in.d;
  const double ha = d.h1a + d.h2a, hb = d.h1b + d.h2b;
  const double lin_hu = d.h1a * nz1 + d.h1b * nz2, const_hu = ha * in.xb1 + hb * in.xb2;
  const double lin_h = ha * nx1 + hb * nx2, const_h = ha * in.xb1 + hb * in.xb2;
  const double lin_q = d.qz1 * nx1 + d.qz2 * nx2 + d.qu * nu;
  const double const_q = d.qz1 * in.xb1 + d.qz2 * in.xb2 + d.qt;
  const double poc1 = Norm2(Po * C1(n));
  const double binv = binv_;
  LyapunovBounds out;
  out.a = poc1 / (w * w) * (lin_q + lin_h + lin_hu) + gamma * binv * lin_hu;
  out.b = poc1 / (w * w) * (const_q + const_h + const_hu) + gamma * binv * (in.xb3 + const_hu);
  const MatrixXd P = CompositeP(Pc, Po, gamma);
  // Q_Y1 for this P (docs/theory.md §6).
  const MatrixXd& As = As_;
  MatrixXd Q = LyapunovDecreaseMatrix(P, As, w);
  Q = (0.5 * (Q + Q.transpose())).eval();
  out.lambda_min_QY1_estimate = SymmetricLambdaMin(Q);
  Eigen::SelfAdjointEigenSolver<MatrixXd> ep(0.5 * (P + P.transpose()), Eigen::EigenvaluesOnly);
  double pmin = ep.eigenvalues()(0), pmax = ep.eigenvalues()(N - 1);
  if (rigor == BoundRigor::kVerified) {
    // λ_min(Q_Y1), λ_min(P) from below and λ_max(P) from above, each proved with the
    // rounding of its own computation: |fl(PA_s) − PA_s| ≤ γ_N|P||A_s| (numerics/verified.h).
    constexpr double u = kUnitRoundoff;
    const double gN = RoundingGamma(N + 2);
    const MatrixXd Gp = P.cwiseAbs() * As.cwiseAbs();
    const MatrixXd F = (gN * (Gp + Gp.transpose()) / w + 4.0 * u * Q.cwiseAbs()) * (1.0 + gN);
    const std::optional<double> qlo = VerifiedPositiveLambdaMin(Q, F);
    MatrixXd Ps = P;
    for (int i = 0; i < N; ++i)
      for (int j = i + 1; j < N; ++j) Ps(i, j) = Ps(j, i) = 0.5 * (P(i, j) + P(j, i));
    const std::optional<double> plo = VerifiedPositiveLambdaMin(Ps);
    out.lambda_min_QY1 = qlo.value_or(0.0);
    pmin = plo.value_or(0.0);
    pmax = VerifiedLambdaMaxUpperBound(Ps);
    if (!qlo || !plo) return out;  // valid = false: no proved positive λ_min
  } else {
    out.lambda_min_QY1 = out.lambda_min_QY1_estimate;
  }
  out.Lambda_V = 0.5 * w * out.lambda_min_QY1 - out.a;
  out.Gamma_V = out.b;
  out.valid = out.Lambda_V > 0.0 && pmin > 0.0 && std::isfinite(pmax) && std::isfinite(out.Gamma_V);
  if (!out.valid) return out;
  const double r = out.Gamma_V / out.Lambda_V;
  out.paper_ultimate_zeta = r;
  out.ultimate_zeta = std::sqrt(pmax / pmin) * r;
  // (P⁻¹)_ii = d_i²((DPD)⁻¹)_ii with D = diag(P)^{-1/2}: computed by Cholesky of DPD, whose
  // relative error is ≲ N·cond(DPD)·u; inflated by ten times that (no bound when it
  // exceeds 1e-3).
  const Eigen::VectorXd dsc = P.diagonal().cwiseSqrt().cwiseInverse();
  const MatrixXd Pd = dsc.asDiagonal() * P * dsc.asDiagonal();
  Eigen::SelfAdjointEigenSolver<MatrixXd> ed(0.5 * (Pd + Pd.transpose()), Eigen::EigenvaluesOnly);
  const double cond_d = ed.eigenvalues()(N - 1) / ed.eigenvalues()(0);
  const double inflate = 10.0 * N * cond_d * kUnitRoundoff;
  if (rigor == BoundRigor::kVerified && !(inflate < 1e-3 && cond_d > 0.0)) {
    out.valid = false;
    return out;
  }
  const MatrixXd Pdinv =
      Eigen::LLT<MatrixXd>(0.5 * (Pd + Pd.transpose())).solve(MatrixXd::Identity(N, N));
  Eigen::VectorXd Pinv_diag(N);
  for (int i = 0; i < N; ++i) Pinv_diag[i] = dsc[i] * dsc[i] * Pdinv(i, i);
  out.ultimate_e1.resize(n);
  for (int i = 0; i < n; ++i)
    out.ultimate_e1[i] = r * std::sqrt(pmax * Pinv_diag[i] * (1.0 + inflate));
  return out;
}

}  // namespace

// docs/theory.md §8.
LyapunovBounds ComputeLyapunovBounds(const Plant& plant, const ScaledGains& g, const MatrixXd& Pc,
                                     const MatrixXd& Po, double gamma, const BoundInputs& in,
                                     BoundRigor rigor) {
  return BoundsEvaluator(plant, g, in)(Pc, Po, gamma, rigor);
}

BoundTunedCertificate TuneCertificateForBound(const Plant& plant, const ScaledGains& g,
                                              const MatrixXd& Pc0, const MatrixXd& Po0,
                                              const BoundInputs& in,
                                              const std::function<bool()>& stop) {
  const int n = plant.n();
  BoundTunedCertificate out;
  const int nc = 2 * n, no = 3 * n;
  const int mc = nc * (nc + 1) / 2, mo = no * (no + 1) / 2;
  auto unpack = [&](const double* x, MatrixXd& Pc, MatrixXd& Po) {
    MatrixXd Lc = MatrixXd::Zero(nc, nc), Lo = MatrixXd::Zero(no, no);
    int k = 0;
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j <= i; ++j) Lc(i, j) = x[k++];
    for (int i = 0; i < no; ++i)
      for (int j = 0; j <= i; ++j) Lo(i, j) = x[k++];
    Pc = Lc * Lc.transpose();
    Po = Lo * Lo.transpose();
  };
  std::vector<double> x;
  {
    const MatrixXd Lc = Eigen::LLT<MatrixXd>(Pc0).matrixL(),
                   Lo = Eigen::LLT<MatrixXd>(Po0).matrixL();
    for (int i = 0; i < nc; ++i)
      for (int j = 0; j <= i; ++j) x.push_back(Lc(i, j));
    for (int i = 0; i < no; ++i)
      for (int j = 0; j <= i; ++j) x.push_back(Lo(i, j));
  }
  int evaluations = 0;
  const BoundsEvaluator bounds_at(plant, g, in);
  const auto ultimate = [&](std::span<const double> z) {
    ++evaluations;
    MatrixXd Pc, Po;
    unpack(z.data(), Pc, Po);
    const LyapunovBounds b = bounds_at(Pc, Po, 1.0, BoundRigor::kEstimate);
    return b.valid ? b.ultimate_e1.maxCoeff() : 1e300;
  };
  // 400 evaluations per unknown, at most those of 4 axes (mc + mo = 114): beyond, the unknowns
  // grow like n² and each evaluation's eigenvalue problems like n³, and the search is a local
  // improvement of a certificate already verified (8 axes would take ~175k evaluations).
  // Beyond 8 axes (a time budget's runs, workflows/work_budget.h) the evaluations shrink like
  // (48/6n)³, so that the tuning's work stays that of 8 axes (~45k evaluations of 48×48
  // eigenvalue problems).
  constexpr int kMaxTunedUnknowns = 114;
  internal::SubplexOptions o;
  o.max_evaluations = 400 * std::min(mc + mo, kMaxTunedUnknowns);
  if (n > 8) o.max_evaluations = static_cast<int>(o.max_evaluations * std::pow(8.0 / n, 3));
  o.xtol_rel = 1e-6;
  o.stop = stop;
  o.initial_step.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    o.initial_step[i] = 0.1 * std::max(std::abs(x[i]), 1e-3 * std::abs(x[0]) + 1e-300);
  double best = 0.0;
  out.note = internal::Subplex(ultimate, x, best, o);
  out.evaluations = evaluations;
  unpack(x.data(), out.Pc, out.Po);
  out.bounds = ComputeLyapunovBounds(plant, g, out.Pc, out.Po, 1.0, in);
  // Re-verify: the certificate behind a bound must be a certificate.
  out.found = out.bounds.valid && VerifyCertificate(plant, g, out.Pc, out.Po).certified();
  return out;
}

}  // namespace adrcert
