#include "analysis/lmi/robust_edge.h"

#include <utility>

#include "numerics/sdp/barrier.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

RobustEdgeLmi::RobustEdgeLmi(const std::vector<MatrixXd>& Ahat, double tau, double omega0,
                             double rho_min, double eps)
    : Ahat_(&Ahat),
      tau_(tau),
      omega0_(omega0),
      rho_min_(rho_min),
      eps_(eps),
      vars_(UpperTriangleEntries({{0, kLag}})) {}

SdpProblem RobustEdgeLmi::Build(const VectorXd& cs) const {
  constexpr int kN = kStates, kU = kLag, kM = kEntries;
  const double eps = eps_;
  SdpProblem prob;
  prob.c = VectorXd::Zero(kM + 1);
  prob.c[kM] = 1.0;
  auto with_margin = [eps](MatrixXd F) {
    F -= eps * MatrixXd(F.diagonal().asDiagonal());
    return F;
  };
  for (const MatrixXd& Av : *Ahat_) {
    const MatrixXd A = cs.asDiagonal() * Av * cs.cwiseInverse().asDiagonal();
    AffineLmiBlock b;
    MatrixXd J = MatrixXd::Zero(kN, kN);
    J(kU, kU) = 1.0;
    b.F0 = with_margin(-(J * A + A.transpose() * J));
    for (const auto& [i, j] : vars_) b.Fk.push_back(with_margin(LyapunovBasisTerm(A, i, j)));
    MatrixXd L = MatrixXd::Zero(kN, kN);
    L(kU, kU) = 2.0 * tau_ / omega0_;  // 2ρ(τ/ω0)·d·E (d = 1; E and C commute)
    b.Fk.push_back(with_margin(L));
    // Low-rank form for the Newton derivatives (sdp/barrier.h); ρ a diagonal term.
    SetLyapunovTerms(A, vars_, eps, kM + 1, b);
    b.terms[kM].push_back({kU, kU, (1.0 - eps) * tau_ / omega0_});
    prob.blocks.push_back(std::move(b));
  }
  prob.blocks.push_back(EntriesPositiveBlock(vars_, 0, kU, eps, kM + 1));  // P5 ≻ 0
  prob.blocks.push_back(LowerBoundBlock(rho_min_, kM, kM + 1));  // ρ > ρ_min: no claim beyond
  return prob;
}

VectorXd RobustEdgeLmi::ToY(const MatrixXd& P5, double rho) const {
  VectorXd y(kEntries + 1);
  for (int k = 0; k < kEntries; ++k) y[k] = P5(vars_[k].first, vars_[k].second);
  y[kEntries] = rho;
  return y;
}

}  // namespace adrcert::internal
