#include "analysis/lmi/ellipsoid.h"

namespace adrcert::internal {

using Eigen::MatrixXd;
using Eigen::VectorXd;

EllipsoidLmi::EllipsoidLmi(const std::vector<MatrixXd>& A, const MatrixXd& G, const VectorXd& c,
                           double a, double trace_cap) {
  N = static_cast<int>(G.rows());
  m = static_cast<int>(G.cols());
  for (int i = 0; i < N; ++i)
    for (int j = i; j < N; ++j) pairs.emplace_back(i, j);
  const int K = static_cast<int>(pairs.size()) + m;
  auto E = [&](int k) {
    MatrixXd M = MatrixXd::Zero(N, N);
    const auto [i, j] = pairs[static_cast<std::size_t>(k)];
    M(i, j) = 1.0;
    M(j, i) = 1.0;
    return M;
  };
  for (const MatrixXd& Av : A) {  // −[A Q + Q Aᵀ + aQ, G; Gᵀ, −diag μ] ≻ 0
    AffineLmiBlock b;
    b.F0 = MatrixXd::Zero(N + m, N + m);
    b.F0.topRightCorner(N, m) = -G;
    b.F0.bottomLeftCorner(m, N) = -G.transpose();
    for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
      const MatrixXd Ek = E(k);
      MatrixXd F = MatrixXd::Zero(N + m, N + m);
      F.topLeftCorner(N, N) = -(Av * Ek + Ek * Av.transpose() + a * Ek);
      b.Fk.push_back(std::move(F));
    }
    for (int j = 0; j < m; ++j) {
      MatrixXd F = MatrixXd::Zero(N + m, N + m);
      F(N + j, N + j) = 1.0;
      b.Fk.push_back(std::move(F));
    }
    problem.blocks.push_back(std::move(b));
  }
  AffineLmiBlock q, simplex, cap;  // Q ≻ 0, a − Σμ > 0, cap − tr Q > 0
  q.F0 = MatrixXd::Zero(N, N);
  simplex.F0 = MatrixXd::Constant(1, 1, a);
  cap.F0 = MatrixXd::Constant(1, 1, trace_cap);
  for (int k = 0; k < K; ++k) {
    const bool is_q = k < static_cast<int>(pairs.size());
    q.Fk.push_back(is_q ? E(k) : MatrixXd::Zero(N, N));
    simplex.Fk.push_back(MatrixXd::Constant(1, 1, is_q ? 0.0 : -1.0));
    const bool diag = is_q && pairs[static_cast<std::size_t>(k)].first ==
                                  pairs[static_cast<std::size_t>(k)].second;
    cap.Fk.push_back(MatrixXd::Constant(1, 1, diag ? -1.0 : 0.0));
  }
  problem.blocks.push_back(std::move(q));
  problem.blocks.push_back(std::move(simplex));
  problem.blocks.push_back(std::move(cap));
  problem.c = VectorXd::Zero(K);
  for (int k = 0; k < static_cast<int>(pairs.size()); ++k) {
    const auto [i, j] = pairs[static_cast<std::size_t>(k)];
    problem.c[k] = i == j ? c[i] * c[i] : 2.0 * c[i] * c[j];
  }
}
VectorXd EllipsoidLmi::ToY(const MatrixXd& Q, const VectorXd& mu) const {
  VectorXd y(static_cast<Eigen::Index>(pairs.size()) + m);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    y[static_cast<Eigen::Index>(k)] = Q(pairs[k].first, pairs[k].second);
  y.tail(m) = mu;
  return y;
}
MatrixXd EllipsoidLmi::Q(const VectorXd& y) const {
  MatrixXd M(N, N);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    M(pairs[k].first, pairs[k].second) = y[static_cast<Eigen::Index>(k)];
    M(pairs[k].second, pairs[k].first) = y[static_cast<Eigen::Index>(k)];
  }
  return M;
}

}  // namespace adrcert::internal
