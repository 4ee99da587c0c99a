#include "analysis/lmi/block_diagonal.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "adrcert/analysis/certificate.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

std::optional<double> LogDetPositiveDefinite(const MatrixXd& M, MatrixXd* inverse) {
  Eigen::LLT<MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const auto& Lm = llt.matrixLLT();
  double ld = 0.0;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    if (!(Lm(i, i) > 0.0)) return std::nullopt;
    ld += 2.0 * std::log(Lm(i, i));
  }
  if (inverse) *inverse = llt.solve(MatrixXd::Identity(M.rows(), M.rows()));
  return ld;
}

BlockLmi::BlockLmi(int n) : n_(n), N_(6 * n) {
  for (int i = 0; i < 2 * n; ++i)
    for (int j = i; j < 2 * n; ++j) vars_.emplace_back(i, j);
  for (int i = 2 * n; i < 5 * n; ++i)
    for (int j = i; j < 5 * n; ++j) vars_.emplace_back(i, j);
  m_ = static_cast<int>(vars_.size());
}

void BlockLmi::SetDynamics(MatrixXd As, double omega) {
  A_ = std::move(As);
  omega_ = omega;
}

// F makes the diagonal of Q̂ = F Q F one where it is positive (else that of P̂), with a
// common value on the ũ block.
void BlockLmi::Recenter(const MatrixXd& P_ref) {
  const int n = n_, N = N_;
  const MatrixXd Qr = LyapunovDecreaseMatrix(P_ref, A_, omega_);
  f_.resize(N);
  for (int i = 0; i < N; ++i) {
    const double q = Qr(i, i), p = P_ref(i, i);
    f_[i] = q > 0.0 && std::isfinite(q) ? 1.0 / std::sqrt(q) : 1.0 / std::sqrt(p);
  }
  f_.tail(n).setConstant(std::exp(f_.tail(n).array().log().mean()));
  const MatrixXd Ah = f_.cwiseInverse().asDiagonal() * A_ * f_.asDiagonal();
  // Normalization Σ_i w_i P̂_ii = N with w_i = 1/P̂_ref,ii, so every term is 1 at the
  // reference and eliminating γ̂ = (N − Σ_{i∉ũ} w_i P̂_ii)/(n w_u) involves no cancellation
  // (a plain trace would: P̂_uu can be 1e-8 of the rest when ωT is small).
  const VectorXd pref = (f_.asDiagonal() * P_ref * f_.asDiagonal()).diagonal();
  w_ = pref.cwiseInverse();
  MatrixXd Eu = MatrixXd::Zero(N, N);
  Eu.block(5 * n, 5 * n, n, n).setIdentity();
  const double wu = w_[5 * n];
  const MatrixXd Eg = Eu * (static_cast<double>(N) / (n * wu));
  p0_ = Eg;
  q0_ = LyapunovDecreaseMatrix(Eg, Ah, omega_);
  Qk_.resize(m_);
  Pk_.resize(m_);
  for (int k = 0; k < m_; ++k) {
    const auto [i, j] = vars_[k];
    MatrixXd E = MatrixXd::Zero(N, N);
    E(i, j) = 1.0;
    E(j, i) = 1.0;
    if (i == j) E -= Eu * (w_[i] / (n * wu));  // e_i e_iᵀ − (w_i/(n w_u)) E_ũ
    Pk_[k] = E;
    Qk_[k] = LyapunovDecreaseMatrix(E, Ah, omega_);
  }
}

VectorXd BlockLmi::ToY(const MatrixXd& P) const {
  MatrixXd Ph = f_.asDiagonal() * P * f_.asDiagonal();
  Ph *= N_ / w_.dot(Ph.diagonal());
  VectorXd y(m_);
  for (int k = 0; k < m_; ++k) y[k] = Ph(vars_[k].first, vars_[k].second);
  return y;
}

MatrixXd BlockLmi::PHat(const VectorXd& y) const {
  MatrixXd P = p0_;
  for (int k = 0; k < m_; ++k) P += y[k] * Pk_[k];
  return P;
}

MatrixXd BlockLmi::QHat(const VectorXd& y) const {
  MatrixXd Q = q0_;
  for (int k = 0; k < m_; ++k) Q += y[k] * Qk_[k];
  return Q;
}

MatrixXd BlockLmi::ToP(const VectorXd& y) const {
  return f_.cwiseInverse().asDiagonal() * PHat(y) * f_.cwiseInverse().asDiagonal();
}

double BlockLmi::MarginOf(const MatrixXd& P) const {
  return GeneralizedLambdaMin(LyapunovDecreaseMatrix(P, A_, omega_), 0.5 * (P + P.transpose()))
      .value_or(-std::numeric_limits<double>::infinity());
}

SdpProblem BlockLmi::PhaseOneProblem(const MatrixXd& R) const {
  SdpProblem p;
  p.blocks.resize(2);
  AffineLmiBlock &decrease = p.blocks[0], &positive = p.blocks[1];
  decrease.F0 = q0_;
  decrease.Fk = Qk_;
  decrease.Fk.push_back(-R);
  positive.F0 = p0_;
  positive.Fk = Pk_;
  positive.Fk.push_back(MatrixXd::Zero(N_, N_));
  p.c = VectorXd::Zero(m_ + 1);
  p.c[m_] = -1.0;
  return p;
}

}  // namespace adrcert::internal
