#include "adrcert/numerics/positive_definite.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "check.h"

namespace adrcert {

PositiveDefiniteCheck CheckPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            double relative_margin,
                                            bool compute_scaled_lambda_min) {
  if (Q.rows() != Q.cols() || Q.rows() == 0)
    internal::Fail("Q", "a " + internal::Size(Q.rows(), Q.cols()) + " matrix",
                   "a non-empty square matrix");
  if (!(relative_margin >= 0.0 && relative_margin < 1.0))
    internal::Fail("relative_margin", internal::Num(relative_margin), "a number in [0, 1)");
  PositiveDefiniteCheck out;
  out.margin = relative_margin;
  const Eigen::Index N = Q.rows();
  Eigen::VectorXd d(N);
  for (Eigen::Index i = 0; i < N; ++i) {
    if (!(Q(i, i) > 0.0) || !std::isfinite(Q(i, i))) return out;  // not PD
    d[i] = 1.0 / std::sqrt(Q(i, i));
  }
  // D·sym(Q)·D entrywise (one buffer; the Cholesky factorizes it in place).
  Eigen::MatrixXd S(N, N);
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = 0; i < N; ++i) S(i, j) = (d[i] * (0.5 * (Q(i, j) + Q(j, i)))) * d[j];
  if (!S.allFinite()) return out;
  if (compute_scaled_lambda_min) out.scaled_lambda_min = SymmetricLambdaMin(S);
  S.diagonal().array() -= relative_margin;
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(S);
  out.positive_definite = llt.info() == Eigen::Success;
  return out;
}

bool PositiveDefiniteInPlace(Eigen::Ref<Eigen::MatrixXd> Q, double relative_margin) {
  if (Q.rows() != Q.cols() || Q.rows() == 0)
    internal::Fail("Q", "a " + internal::Size(Q.rows(), Q.cols()) + " matrix",
                   "a non-empty square matrix");
  if (!(relative_margin >= 0.0 && relative_margin < 1.0))
    internal::Fail("relative_margin", internal::Num(relative_margin), "a number in [0, 1)");
  const Eigen::Index N = Q.rows();
  // D's entries as CheckPositiveDefinite computes them, on the stack for the usual sizes.
  constexpr Eigen::Index kStack = 64;
  double stack[kStack];
  std::vector<double> heap(N > kStack ? static_cast<std::size_t>(N) : 0);
  double* d = N > kStack ? heap.data() : stack;
  for (Eigen::Index i = 0; i < N; ++i) {
    if (!(Q(i, i) > 0.0) || !std::isfinite(Q(i, i))) return false;
    d[i] = 1.0 / std::sqrt(Q(i, i));
  }
  // The lower triangle of D·sym(Q)·D as CheckPositiveDefinite forms it, column by column
  // (the upper triangle is read before the lower one is written).
  bool finite = true;
  for (Eigen::Index j = 0; j < N; ++j) {
    for (Eigen::Index i = j + 1; i < N; ++i) {
      Q(i, j) = (d[i] * (0.5 * (Q(i, j) + Q(j, i)))) * d[j];
      finite = finite && std::isfinite(Q(i, j));
    }
  }
  for (Eigen::Index j = 0; j < N; ++j) {
    Q(j, j) = (d[j] * (0.5 * (Q(j, j) + Q(j, j)))) * d[j] - relative_margin;
    finite = finite && std::isfinite(Q(j, j));
  }
  if (!finite) return false;
  const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Lower> llt(Q);
  return llt.info() == Eigen::Success;
}

double SymmetricLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

double GeneralizedLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                            const Eigen::Ref<const Eigen::MatrixXd>& P) {
  if (Q.rows() != Q.cols() || P.rows() != Q.rows() || P.cols() != Q.cols())
    internal::Fail("P", "a " + internal::Size(P.rows(), P.cols()) + " matrix",
                   "the size of Q (" + internal::Size(Q.rows(), Q.cols()) + ")");
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success)
    internal::Fail("P", "a matrix that is not positive definite", "a positive definite matrix");
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd M = L.triangularView<Eigen::Lower>().solve(Q);
  M = L.triangularView<Eigen::Lower>().solve(M.transpose()).transpose().eval();
  return SymmetricLambdaMin(0.5 * (M + M.transpose()));
}

}  // namespace adrcert
