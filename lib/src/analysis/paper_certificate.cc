#include "adrcert/analysis/paper_certificate.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/common/fields.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/verified.h"
#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;

// The pieces of (eq:general:stability:Y1) grouped by power of ω.
struct QY1Parts {
  MatrixXd q0, ma, mb, mt;
};

QY1Parts BuildParts(const Plant& plant, const ScaledGains& g, const MatrixXd& Pc,
                    const MatrixXd& Po) {
  const int n = plant.n();
  internal::CheckGainsMatchPlant(g.n(), n);
  internal::CheckMatrixSize(Pc, 2 * n, 2 * n, "Pc");
  internal::CheckMatrixSize(Po, 3 * n, 3 * n, "Po");
  const double k = g.kappa;
  const MatrixXd& B = plant.B;
  const MatrixXd Binv = B.inverse();
  const MatrixXd hc = Hc(g.kp, g.kd), ho = Ho(g.k1, g.k2, g.k3);
  const MatrixXd w1 = W1(g.kp, g.kd), kc = Kc(g.kp, g.kd), w2 = W2(g.kp, g.kd);
  const MatrixXd d3 = Delta(3, k, n);
  // Q̄ := −(H̄ᵀP̄ + P̄H̄) (docs/theory.md §5 corrected form, §7 parametrization).
  const MatrixXd Qc = -(hc.transpose() * Pc + Pc * hc);
  const MatrixXd Qo = -(ho.transpose() * Po + Po * ho);

  QY1Parts p;
  const int N = 6 * n;
  p.q0 = MatrixXd::Zero(N, N);
  p.ma = MatrixXd::Zero(N, N);
  p.mb = MatrixXd::Zero(N, N);
  p.mt = MatrixXd::Zero(N, N);
  p.q0.block(0, 0, 2 * n, 2 * n) = k * Qc;         // κ Q̄c
  const MatrixXd q12 = -(1.0 / k) * Pc * w1 * d3;  // −κ⁻¹ P̄c W̄1 Δ3(κ)
  p.q0.block(0, 2 * n, 2 * n, 3 * n) = q12;
  p.q0.block(2 * n, 0, 3 * n, 2 * n) = q12.transpose();
  p.q0.block(2 * n, 2 * n, 3 * n, 3 * n) = Qo;  // Q̄o
  // Q13 = −κ⁻¹ω⁻² P̄c C2 B − κ³ω² (B⁻¹ K̄c H̄c)ᵀ
  const MatrixXd a13 = -(1.0 / k) * Pc * C2(n) * B;
  const MatrixXd b13 = -(k * k * k) * (Binv * kc * hc).transpose();
  // Q23 = −ω⁻² P̄o C0 B − ω² (B⁻¹(κ K̄c W̄1 Δ3(κ) + W̄2 Δ3(κ) H̄o))ᵀ
  const MatrixXd a23 = -Po * C0(n) * B;
  const MatrixXd b23 = -(Binv * (k * kc * w1 * d3 + w2 * d3 * ho)).transpose();
  p.ma.block(0, 5 * n, 2 * n, n) = a13;
  p.ma.block(2 * n, 5 * n, 3 * n, n) = a23;
  p.mb.block(0, 5 * n, 2 * n, n) = b13;
  p.mb.block(2 * n, 5 * n, 3 * n, n) = b23;
  p.ma.block(5 * n, 0, n, 5 * n) = p.ma.block(0, 5 * n, 5 * n, n).transpose();
  p.mb.block(5 * n, 0, n, 5 * n) = p.mb.block(0, 5 * n, 5 * n, n).transpose();
  p.mt.block(5 * n, 5 * n, n, n) = 2.0 * MatrixXd(plant.T.cwiseInverse().asDiagonal());  // 2ω⁻¹T⁻¹
  return p;
}

void Combine(const MatrixXd& q0, const MatrixXd& ma, const MatrixXd& mb, const MatrixXd& mt,
             double omega, MatrixXd& out) {
  const double w2 = omega * omega;
  out = q0;
  out.noalias() += (1.0 / w2) * ma;
  out.noalias() += w2 * mb;
  out.noalias() += (1.0 / omega) * mt;
}
}  // namespace

// (eq:general:Lyapunov equation), corrected form H̄ᵀP̄ + P̄H̄ = −Q̄ (docs/theory.md §5).
ScaledLyapunovPair SolveScaledLyapunov(const ScaledGains& g, const CertificateWeights& w) {
  const LyapunovSolution c = SolveContinuousLyapunov(Hc(g.kp, g.kd), w.Qc);
  const LyapunovSolution o = SolveContinuousLyapunov(Ho(g.k1, g.k2, g.k3), w.Qo);
  return {c.P, o.P, c.relative_residual, o.relative_residual};
}

// (eq:general:stability:Y1), docs/theory.md §6.
MatrixXd QY1Matrix(const Plant& plant, const ScaledGains& gains, const MatrixXd& Pc,
                   const MatrixXd& Po) {
  internal::CheckPositive(gains.omega, "gains.omega");
  MatrixXd out;
  const QY1Parts p = BuildParts(plant, gains, Pc, Po);
  Combine(p.q0, p.ma, p.mb, p.mt, gains.omega, out);
  return out;
}

// Q_Y1 = −(P A_s + A_sᵀ P)/ω, P = diag(P̄c, P̄o, I) — the identity of docs/theory.md §6.
MatrixXd QY1FromScaledDynamics(const Plant& plant, const ScaledGains& gains, const MatrixXd& Pc,
                               const MatrixXd& Po) {
  return LyapunovDecreaseMatrix(CompositeP(Pc, Po), ScaledErrorDynamicsMatrix(plant, gains),
                                gains.omega);
}

QY1Family::QY1Family(const Plant& plant, const ScaledGains& gains, const MatrixXd& Pc,
                     const MatrixXd& Po) {
  QY1Parts p = BuildParts(plant, gains, Pc, Po);
  q0_ = std::move(p.q0);
  ma_ = std::move(p.ma);
  mb_ = std::move(p.mb);
  mt_ = std::move(p.mt);
}

void QY1Family::Evaluate(double omega, MatrixXd& out) const {
  Combine(q0_, ma_, mb_, mt_, omega, out);  // by reference: no copies per ω
}

MatrixXd QY1Family::Evaluate(double omega) const {
  MatrixXd out;
  Evaluate(omega, out);
  return out;
}

// T enters Q_Y1 only through 2ω⁻¹T⁻¹ (docs/theory.md §6). With Q = [R q; qᵀ D], D = 2ω⁻¹T⁻¹,
// Q(sT) ≻ 0 ⇔ R ≻ 0 and D/s − qᵀR⁻¹q ≻ 0 ⇔ s < 1/λ_max(D^{-1/2} qᵀR⁻¹q D^{-1/2}).
std::optional<double> CertifiedTimeConstantScale(const MatrixXd& QY1, const Plant& plant,
                                                 double omega) {
  const int n = plant.n();
  const int r = 5 * n;
  internal::CheckMatrixSize(QY1, 6 * n, 6 * n, "QY1");
  const MatrixXd R = 0.5 * (QY1.topLeftCorner(r, r) + QY1.topLeftCorner(r, r).transpose());
  Eigen::LLT<MatrixXd> llt(R);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const MatrixXd q = QY1.block(0, r, r, n);
  const Eigen::VectorXd dinv_sqrt = (omega * plant.T / 2.0).cwiseSqrt();
  const MatrixXd G =
      dinv_sqrt.asDiagonal() * (q.transpose() * llt.solve(q)) * dinv_sqrt.asDiagonal();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(0.5 * (G + G.transpose()), Eigen::EigenvaluesOnly);
  const double lmax = es.eigenvalues()(n - 1);
  if (!(lmax > 0.0)) return std::nullopt;  // q = 0 cannot occur for Hurwitz K̄ and B ≠ 0
  return 1.0 / lmax;
}

PaperCertificate EvaluatePaperCertificate(const Plant& plant, const ScaledGains& gains,
                                          const CertificateWeights& weights) {
  PaperCertificate out;
  out.Qc = weights.Qc;
  out.Qo = weights.Qo;
  if (!plant.model_matches()) return out;  // kNotApplicable
  out.lyapunov = SolveScaledLyapunov(gains, weights);
  const CertificateVerification v =
      VerifyCertificate(plant, gains, out.lyapunov.Pc, out.lyapunov.Po, true);
  out.QY1 = v.QY1;
  out.identity_mismatch = v.identity_mismatch;
  out.check = v.check;
  const Eigen::MatrixXd P = CompositeP(out.lyapunov.Pc, out.lyapunov.Po);
  const Eigen::MatrixXd Qs = 0.5 * (out.QY1 + out.QY1.transpose());
  // Certified: proved lower bounds; else the (non-positive) double estimates, NaN-free.
  if (v.status == CertificateVerification::Status::kCertified) {
    out.lambda_min = VerifiedPositiveLambdaMin(Qs).value_or(0.0);
    out.decay_margin = VerifiedGeneralizedLambdaMin(Qs, P).value_or(0.0);
  } else {
    out.lambda_min = std::min(SymmetricLambdaMin(Qs), 0.0);
    out.decay_margin = std::min(GeneralizedLambdaMin(Qs, P).value_or(0.0), 0.0);
  }
  switch (v.status) {
    case CertificateVerification::Status::kCertified:
      out.status = PaperCertificate::Status::kCertified;
      break;
    case CertificateVerification::Status::kNotPositiveDefinite:
      out.status = PaperCertificate::Status::kNotPositiveDefinite;
      break;
    case CertificateVerification::Status::kConstructionsDisagree:
    case CertificateVerification::Status::kBlocksNotPositiveDefinite:
      out.status = PaperCertificate::Status::kVerificationFailed;
      break;
  }
  out.T_scale = CertifiedTimeConstantScale(out.QY1, plant, gains.omega);
  if (out.T_scale) out.T_cert = *out.T_scale * plant.T;
  return out;
}

std::string_view ToString(PaperCertificate::Status s) {
  // In declaration order: kCertified, kNotPositiveDefinite, kVerificationFailed, kNotApplicable.
  return NameByIndex(
      s, {"certified", "not_positive_definite", "verification_failed", "not_applicable"});
}

IntervalSet PaperCertificateOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                           const CertificateWeights& weights,
                                           const LogScanOptions& options) {
  if (!plant.model_matches()) {
    if (const std::string err = options.Validate(); !err.empty()) throw std::invalid_argument(err);
    IntervalSet empty;
    empty.range_lo = options.lo;
    empty.range_hi = options.hi;
    return empty;
  }
  const ScaledLyapunovPair lyap = SolveScaledLyapunov(gains, weights);
  const QY1Family family(plant, gains, lyap.Pc, lyap.Po);
  MatrixXd buffer;
  auto certified = [&](double omega) {
    family.Evaluate(omega, buffer);
    return PositiveDefiniteInPlace(buffer);
  };
  IntervalSet set = FindIntervalsLog(certified, options);
  // Re-verify each interval at an interior point by the independent construction.
  std::vector<Interval> kept;
  for (const Interval& iv : set.intervals) {
    ScaledGains g = gains;
    g.omega = iv.hi ? std::sqrt(std::max(iv.lo, set.range_lo) * *iv.hi) : set.range_hi;
    const bool ok = VerifyCertificate(plant, g, lyap.Pc, lyap.Po).certified();
    if (ok)
      kept.push_back(iv);
    else
      ++set.verification_failures;
  }
  set.intervals = std::move(kept);
  return set;
}

}  // namespace adrcert
