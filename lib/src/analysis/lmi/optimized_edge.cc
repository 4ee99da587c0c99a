#include "analysis/lmi/optimized_edge.h"

#include <utility>

#include "adrcert/numerics/positive_definite.h"
#include "numerics/sdp/barrier.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

OptimizedEdgeLmi::OptimizedEdgeLmi(int n, MatrixXd A0, VectorXd Et, double omega0, double rho_min)
    : n_(n),
      A0_(std::move(A0)),
      Et_(std::move(Et)),
      omega0_(omega0),
      rho_min_(rho_min),
      vars_(UpperTriangleEntries({{0, 2 * n}, {2 * n, 3 * n}})) {}

SdpProblem OptimizedEdgeLmi::Build(const VectorXd& sigma) const {
  const int n = n_, N = 6 * n, m = variables() - 1;
  const double su = sigma[5 * n];
  const double gamma_u = 1.0 / (su * su);
  const MatrixXd A = sigma.asDiagonal() * A0_ * sigma.cwiseInverse().asDiagonal();
  SdpProblem prob;
  prob.c = VectorXd::Zero(m + 1);
  prob.c[m] = 1.0;
  AffineLmiBlock main;  // G(P') + 2(ρ/ω0)γ'E ≻ 0, with a margin
  MatrixXd J = MatrixXd::Zero(N, N);
  J.bottomRightCorner(n, n).setIdentity();
  J *= gamma_u;
  main.F0 = -(J * A + A.transpose() * J);
  main.Fk.resize(m + 1);
  for (int k = 0; k < m; ++k) main.Fk[k] = LyapunovBasisTerm(A, vars_[k].first, vars_[k].second);
  main.Fk[m] = (2.0 * gamma_u / omega0_) * Et_.asDiagonal();
  // F − ε·Diag(F) ≻ 0 (affine too) is λ_min(D F D) > ε for D = Diag(F)^-½: the scale-free
  // test of CheckPositiveDefinite, which diagonal congruences leave unchanged. ε = 3× its
  // margin, so the end point passes VerifyCertificate.
  const double eps = 3.0 * kDefaultPositiveDefiniteMargin;
  main.F0 -= eps * MatrixXd(main.F0.diagonal().asDiagonal());
  for (MatrixXd& F : main.Fk) F -= eps * MatrixXd(F.diagonal().asDiagonal());
  // Low-rank form for the Newton derivatives (sdp/barrier.h, SetLyapunovTerms); ρ gives
  // diagonal terms.
  SetLyapunovTerms(A, vars_, eps, m + 1, main);
  for (int i = 0; i < n; ++i)
    main.terms[m].push_back(
        {5 * n + i, 5 * n + i, (1.0 - eps) * gamma_u / omega0_ * Et_[5 * n + i]});
  prob.blocks.push_back(std::move(main));
  prob.blocks.push_back(EntriesPositiveBlock(vars_, 0, 2 * n, 0.0, m + 1));      // P'c ≻ 0
  prob.blocks.push_back(EntriesPositiveBlock(vars_, 2 * n, 3 * n, 0.0, m + 1));  // P'o ≻ 0
  prob.blocks.push_back(LowerBoundBlock(rho_min_, m, m + 1));                    // ρ > ρ_min
  return prob;
}

VectorXd OptimizedEdgeLmi::ToY(const MatrixXd& Ph, double rho, const VectorXd& sigma) const {
  const int m = variables() - 1;
  VectorXd y(m + 1);
  for (int k = 0; k < m; ++k)
    y[k] = Ph(vars_[k].first, vars_[k].second) / (sigma[vars_[k].first] * sigma[vars_[k].second]);
  y[m] = rho;
  return y;
}

MatrixXd OptimizedEdgeLmi::ToPhat(const VectorXd& y, const VectorXd& sigma) const {
  MatrixXd Ph = MatrixXd::Zero(5 * n_, 5 * n_);
  for (int k = 0; k + 1 < variables(); ++k) {
    const auto [i, j] = vars_[k];
    Ph(i, j) = Ph(j, i) = y[k] * sigma[i] * sigma[j];
  }
  return Ph;
}

}  // namespace adrcert::internal
