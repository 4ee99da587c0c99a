#include "analysis/lmi/robust_margin.h"

#include <algorithm>

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// The normalization I ⪯ P ⪯ cI (c = kRobustMaxCondition) of P = Σ_k w_k y_k E_k, the margin
// variable t (last) absent from both blocks.
void AddConditionBounds(const std::vector<MatrixXd>& E,
                        const std::vector<std::pair<int, int>>& entries,
                        const std::vector<double>& w, SdpProblem& p) {
  const Eigen::Index N = E.front().rows();
  const MatrixXd I = MatrixXd::Identity(N, N);
  AffineLmiBlock lower, upper;
  lower.F0 = -I;
  upper.F0 = kRobustMaxCondition * I;
  lower.Z = upper.Z = I;
  for (std::size_t k = 0; k < E.size(); ++k) {
    lower.Fk.push_back(w[k] * E[k]);
    upper.Fk.push_back(-w[k] * E[k]);
    const auto [a, c] = entries[k];
    lower.terms.push_back({{a, c, a == c ? 0.5 * w[k] : w[k]}});
    upper.terms.push_back({{a, c, a == c ? -0.5 * w[k] : -w[k]}});
  }
  lower.Fk.push_back(MatrixXd::Zero(N, N));
  upper.Fk.push_back(MatrixXd::Zero(N, N));
  lower.terms.emplace_back();
  upper.terms.emplace_back();
  p.blocks.push_back(std::move(lower));
  p.blocks.push_back(std::move(upper));
}

}  // namespace

RobustBasis::RobustBasis(int N_, bool u_decoupled, int n) : N(N_) {
  const int full = u_decoupled ? N - n : N;
  for (int j = 0; j < full; ++j)
    for (int i = 0; i <= j; ++i) entries.emplace_back(i, j);
  for (int j = full; j < N; ++j) entries.emplace_back(j, j);
}

MatrixXd RobustBasis::E(int k) const {
  MatrixXd M = MatrixXd::Zero(N, N);
  const auto [i, j] = entries[static_cast<std::size_t>(k)];
  M(i, j) = 1.0;
  M(j, i) = 1.0;
  return M;
}

MatrixXd RobustBasis::P(const VectorXd& y) const {
  MatrixXd M = MatrixXd::Zero(N, N);
  for (int k = 0; k < size(); ++k) {
    const auto [i, j] = entries[static_cast<std::size_t>(k)];
    M(i, j) = y[k];
    M(j, i) = y[k];
  }
  return M;
}

VectorXd RobustBasis::Y(const MatrixXd& P) const {
  VectorXd y(size());
  for (int k = 0; k < size(); ++k) {
    const auto [i, j] = entries[static_cast<std::size_t>(k)];
    y[k] = 0.5 * (P(i, j) + P(j, i));
  }
  return y;
}

SdpProblem RobustMarginProblem(const std::vector<MatrixXd>& A, const std::vector<double>& tau,
                               const RobustBasis& basis, const RobustBasis* basis1, int lag_entry,
                               double alpha) {
  SdpProblem p;
  const int K0 = basis.size(), K1 = basis1 ? basis1->size() : 0, K = K0 + K1, N = basis.N;
  const MatrixXd I = MatrixXd::Identity(N, N);
  // Each variable: its basis matrix and whether it multiplies τ.
  std::vector<MatrixXd> E;
  std::vector<std::pair<int, int>> entries;
  for (int k = 0; k < K0; ++k) {
    E.push_back(basis.E(k));
    entries.push_back(basis.entries[static_cast<std::size_t>(k)]);
  }
  for (int k = 0; k < K1; ++k) {
    E.push_back(basis1->E(k));
    entries.push_back(basis1->entries[static_cast<std::size_t>(k)]);
  }
  auto scale = [&](int k, double t) { return k < K0 ? 1.0 : t; };
  // Low-rank form (sdp/barrier.h): with M = −(A + αI) the block is MᵀP + PM − tI, and
  // MᵀE_ab + E_abM = m_a e_bᵀ + e_b m_aᵀ + m_b e_aᵀ + e_a m_bᵀ (m_a = Mᵀe_a), Z = [Mᵀ I].
  for (std::size_t v = 0; v < A.size(); ++v) {
    const MatrixXd& Ai = A[v];
    const double ti = tau.empty() ? 0.0 : tau[v];
    AffineLmiBlock b;
    b.F0 = MatrixXd::Zero(N, N);
    for (int k = 0; k < K; ++k) {
      const MatrixXd& Ek = E[static_cast<std::size_t>(k)];
      b.Fk.push_back(scale(k, ti) * (-(Ai.transpose() * Ek + Ek * Ai) - 2.0 * alpha * Ek));
    }
    b.Fk.push_back(-I);  // −tI
    const MatrixXd M = -(Ai + alpha * I);
    b.Z.resize(N, 2 * N);
    b.Z << M.transpose(), I;
    for (int k = 0; k < K; ++k) {
      const auto [a, c] = entries[static_cast<std::size_t>(k)];
      const double w = scale(k, ti);
      if (a == c)
        b.terms.push_back({{a, N + a, w}});
      else
        b.terms.push_back({{a, N + c, w}, {c, N + a, w}});
    }
    std::vector<LowRankTerm> t_terms;
    for (int i = 0; i < N; ++i) t_terms.push_back({N + i, N + i, -0.5});
    b.terms.push_back(std::move(t_terms));
    p.blocks.push_back(std::move(b));
  }
  std::vector<double> levels = {0.0};
  if (K1 > 0) {
    levels.assign(tau.begin(), tau.end());
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  }
  for (const double tl : levels) {
    std::vector<double> w(static_cast<std::size_t>(K));
    for (int k = 0; k < K; ++k) w[static_cast<std::size_t>(k)] = scale(k, tl);
    AddConditionBounds(E, entries, w, p);
  }
  if (K1 > 0) {  // multi-convexity in τ: P1(ũ,ũ) ≤ 0
    AffineLmiBlock r;
    r.F0 = MatrixXd::Zero(1, 1);
    r.Fk.assign(static_cast<std::size_t>(K + 1), MatrixXd::Zero(1, 1));
    r.Fk[static_cast<std::size_t>(K0 + lag_entry)](0, 0) = -1.0;
    p.blocks.push_back(std::move(r));
  }
  p.c = VectorXd::Zero(K + 1);
  p.c[K] = 1.0;
  return p;
}

SdpProblem SteinMarginProblem(const std::vector<MatrixXd>& A, const RobustBasis& basis,
                              double decay) {
  const double keep = 1.0 - decay;
  SdpProblem p;
  const int K = basis.size(), N = basis.N;
  const MatrixXd I = MatrixXd::Identity(N, N);
  for (const MatrixXd& Ai : A) {
    AffineLmiBlock b;
    b.F0 = MatrixXd::Zero(N, N);
    for (int k = 0; k < K; ++k) {
      const MatrixXd Ek = basis.E(k);
      b.Fk.push_back(keep * Ek - Ai.transpose() * Ek * Ai);
    }
    b.Fk.push_back(-I);  // −tI
    b.Z.resize(N, 2 * N);
    b.Z << I, Ai.transpose();
    for (int k = 0; k < K; ++k) {
      const auto [i, j] = basis.entries[static_cast<std::size_t>(k)];
      const double w = i == j ? 0.5 : 1.0;  // e_ie_iᵀ is 0.5·(e_ie_iᵀ + e_ie_iᵀ)
      b.terms.push_back({{i, j, keep * w}, {N + i, N + j, -w}});
    }
    std::vector<LowRankTerm> t_terms;
    for (int l = 0; l < N; ++l) t_terms.push_back({l, l, -0.5});
    b.terms.push_back(std::move(t_terms));
    p.blocks.push_back(std::move(b));
  }
  std::vector<MatrixXd> E;
  for (int k = 0; k < K; ++k) E.push_back(basis.E(k));
  AddConditionBounds(E, basis.entries, std::vector<double>(static_cast<std::size_t>(K), 1.0), p);
  p.c = VectorXd::Zero(K + 1);
  p.c[K] = 1.0;
  return p;
}

}  // namespace adrcert::internal
