#include "analysis/lmi/block_diagonal.h"

#include <Eigen/Cholesky>
#include <array>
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
  Ah_ = f_.cwiseInverse().asDiagonal() * A_ * f_.asDiagonal();
  omega_basis_ = omega_;
  const MatrixXd& Ah = Ah_;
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
  U0_ = LyapunovDecreaseMatrix(Eu, Ah, omega_);
  Qk_.resize(m_);
  Pk_.resize(m_);
  alpha_.assign(m_, 0.0);
  for (int k = 0; k < m_; ++k) {
    const auto [i, j] = vars_[k];
    MatrixXd E = MatrixXd::Zero(N, N);
    E(i, j) = 1.0;
    E(j, i) = 1.0;
    if (i == j) {
      alpha_[k] = w_[i] / (n * wu);
      E -= Eu * alpha_[k];  // e_i e_iᵀ − (w_i/(n w_u)) E_ũ
    }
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

void BlockLmi::CenterDerivatives(const MatrixXd& W, const MatrixXd& V, double c, VectorXd& g,
                                 MatrixXd& H) const {
  const int N = N_, n = n_, u = 5 * n_;
  // D's columns d_q: the image of e_p e_qᵀ + e_q e_pᵀ is Σ over (p, q), (q, p) of
  // e_p d_qᵀ + d_q e_pᵀ (one term when p = q).
  const MatrixXd D = -Ah_.transpose() / omega_basis_ - (0.5 * c) * MatrixXd::Identity(N, N);
  const MatrixXd WD = W * D;
  const MatrixXd M = D.transpose() * WD;
  const MatrixXd U = U0_ - c * [&] {
    MatrixXd Eu = MatrixXd::Zero(N, N);
    Eu.block(u, u, n, n).setIdentity();
    return Eu;
  }();
  const MatrixXd G = W * U * W;           // tr(W Λ(S) W U) = ⟨Λ(S), G⟩
  const MatrixXd DG = D.transpose() * G;  // ⟨e_p d_qᵀ + d_q e_pᵀ, G⟩ = 2 (DᵀG)(q, p)
  const MatrixXd K = V.middleCols(u, n) * V.middleRows(u, n);  // V E_ũ V
  const double trWU = (W.cwiseProduct(U)).sum();
  const double gammaW = (G.cwiseProduct(U)).sum();  // tr(W U W U)
  const double trVu = V.block(u, u, n, n).trace();
  const double gammaV = K.block(u, u, n, n).trace();  // tr(V E_ũ V E_ũ)
  // The unit entries of S_k: (i, j) and (j, i), or (i, i) once.
  const auto pairs = [&](int k, std::array<std::pair<int, int>, 2>& out) {
    const auto [i, j] = vars_[k];
    out[0] = {i, j};
    out[1] = {j, i};
    return i == j ? 1 : 2;
  };
  std::vector<double> betaW(m_), betaV(m_);
  g.resize(m_);
  for (int k = 0; k < m_; ++k) {
    std::array<std::pair<int, int>, 2> pk;
    const int nk = pairs(k, pk);
    double gw = 0.0, gv = 0.0, bw = 0.0, bv = 0.0;
    for (int a = 0; a < nk; ++a) {
      const auto [p, q] = pk[a];
      gw += 2.0 * WD(p, q);
      gv += V(q, p);
      bw += 2.0 * DG(q, p);
      bv += K(q, p);
    }
    betaW[k] = bw;
    betaV[k] = bv;
    g[k] = gw - alpha_[k] * trWU + gv - alpha_[k] * trVu;
  }
  H.resize(m_, m_);
  for (int k = 0; k < m_; ++k) {
    std::array<std::pair<int, int>, 2> pk;
    const int nk = pairs(k, pk);
    for (int l = k; l < m_; ++l) {
      std::array<std::pair<int, int>, 2> pl;
      const int nl = pairs(l, pl);
      double hw = 0.0, hv = 0.0;
      for (int a = 0; a < nk; ++a) {
        const auto [p, q] = pk[a];
        for (int b = 0; b < nl; ++b) {
          const auto [s, t] = pl[b];
          hw += 2.0 * (WD(s, q) * WD(p, t) + W(p, s) * M(q, t));
          hv += V(t, p) * V(q, s);
        }
      }
      hw += -alpha_[l] * betaW[k] - alpha_[k] * betaW[l] + alpha_[k] * alpha_[l] * gammaW;
      hv += -alpha_[l] * betaV[k] - alpha_[k] * betaV[l] + alpha_[k] * alpha_[l] * gammaV;
      H(k, l) = H(l, k) = hw + hv;
    }
  }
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
  if (n_ <= kMaxAxesDenseDerivatives) return p;
  // The low-rank form of both blocks (numerics/sdp/sdp.h), with the images of
  // CenterDerivatives at c = 0: decrease Z = [I, D], D = −Âᵀ/ω, entry (i, j) of P̂ giving
  // e_i d_jᵀ + d_j e_iᵀ + (i ↔ j) (once for i = j, less α_k times the ũ block's image
  // Σ_u e_u d_uᵀ + d_u e_uᵀ), −R by its entries; positive Z = I, entry (i, j) giving
  // e_ie_jᵀ + e_je_iᵀ (½ of it twice on the diagonal, less α_k/2 on each ũ entry).
  const int N = N_, u0 = 5 * n_;
  decrease.Z.resize(N, 2 * N);
  decrease.Z << MatrixXd::Identity(N, N), -Ah_.transpose() / omega_basis_;
  positive.Z = MatrixXd::Identity(N, N);
  decrease.terms.resize(static_cast<std::size_t>(m_) + 1);
  positive.terms.resize(static_cast<std::size_t>(m_) + 1);
  for (int k = 0; k < m_; ++k) {
    const auto [i, j] = vars_[static_cast<std::size_t>(k)];
    auto& dt = decrease.terms[static_cast<std::size_t>(k)];
    auto& pt = positive.terms[static_cast<std::size_t>(k)];
    dt.push_back({i, N + j, 1.0});
    if (i != j) {
      dt.push_back({j, N + i, 1.0});
      pt.push_back({i, j, 1.0});
      continue;
    }
    pt.push_back({i, i, 0.5});
    for (int v = u0; v < N; ++v) {
      dt.push_back({v, N + v, -alpha_[static_cast<std::size_t>(k)]});
      pt.push_back({v, v, -0.5 * alpha_[static_cast<std::size_t>(k)]});
    }
  }
  auto& rt = decrease.terms[static_cast<std::size_t>(m_)];
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j)
      if (R(i, j) != 0.0) rt.push_back({i, j, i == j ? -0.5 * R(i, i) : -R(i, j)});
  return p;
}

}  // namespace adrcert::internal
