#include "adrcert/numerics/positive_definite.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <vector>

#include "common/check.h"

namespace adrcert {

namespace {

void CheckArguments(Eigen::Index rows, Eigen::Index cols, double relative_margin) {
  if (rows != cols || rows == 0)
    internal::Fail("Q", "a " + internal::Size(rows, cols) + " matrix", "a non-empty square matrix");
  if (!(relative_margin >= 0.0 && relative_margin < 1.0))
    internal::Fail("relative_margin", internal::Num(relative_margin), "a number in [0, 1)");
}

// The lower triangle (diagonal included) of D·sym(Q)·D, D = diag(Q)^{-1/2}, written over Q's
// (the upper triangle is read before the lower one is written; the upper is left as it was,
// and only the lower is read by the Cholesky and the eigenvalue solver). false where a diagonal
// entry is not positive and finite or an entry of the result is not finite.
bool ScaleLowerInPlace(Eigen::Ref<Eigen::MatrixXd> Q) {
  const Eigen::Index N = Q.rows();
  constexpr Eigen::Index kStack = 64;  // D on the stack for the usual sizes
  double stack[kStack];
  std::vector<double> heap(N > kStack ? static_cast<std::size_t>(N) : 0);
  double* d = N > kStack ? heap.data() : stack;
  for (Eigen::Index i = 0; i < N; ++i) {
    if (!(Q(i, i) > 0.0) || !std::isfinite(Q(i, i))) return false;
    d[i] = 1.0 / std::sqrt(Q(i, i));
  }
  bool finite = true;
  for (Eigen::Index j = 0; j < N; ++j)
    for (Eigen::Index i = j + 1; i < N; ++i) {
      Q(i, j) = (d[i] * (0.5 * (Q(i, j) + Q(j, i)))) * d[j];
      finite = finite && std::isfinite(Q(i, j));
    }
  for (Eigen::Index j = 0; j < N; ++j) {
    Q(j, j) = (d[j] * (0.5 * (Q(j, j) + Q(j, j)))) * d[j];
    finite = finite && std::isfinite(Q(j, j));
  }
  return finite;
}

}  // namespace

PositiveDefiniteCheck CheckPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            double relative_margin,
                                            bool compute_scaled_lambda_min) {
  CheckArguments(Q.rows(), Q.cols(), relative_margin);
  PositiveDefiniteCheck out;
  out.margin = relative_margin;
  Eigen::MatrixXd S = Q;                  // one buffer; the Cholesky factorizes it in place
  if (!ScaleLowerInPlace(S)) return out;  // not PD
  if (compute_scaled_lambda_min) out.scaled_lambda_min = SymmetricLambdaMin(S);
  S.diagonal().array() -= relative_margin;
  out.positive_definite = Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(S).info() == Eigen::Success;
  return out;
}

bool PositiveDefiniteInPlace(Eigen::Ref<Eigen::MatrixXd> Q, double relative_margin) {
  CheckArguments(Q.rows(), Q.cols(), relative_margin);
  if (!ScaleLowerInPlace(Q)) return false;
  Q.diagonal().array() -= relative_margin;
  return Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>>(Q).info() == Eigen::Success;
}

double SymmetricLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Q, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0);
}

std::optional<double> GeneralizedLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                           const Eigen::Ref<const Eigen::MatrixXd>& P) {
  if (Q.rows() != Q.cols() || P.rows() != Q.rows() || P.cols() != Q.cols())
    internal::Fail("P", "a " + internal::Size(P.rows(), P.cols()) + " matrix",
                   "the size of Q (" + internal::Size(Q.rows(), Q.cols()) + ")");
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return std::nullopt;
  const Eigen::MatrixXd L = llt.matrixL();
  Eigen::MatrixXd M = L.triangularView<Eigen::Lower>().solve(Q);
  M = L.triangularView<Eigen::Lower>().solve(M.transpose()).transpose().eval();
  return SymmetricLambdaMin(0.5 * (M + M.transpose()));
}

}  // namespace adrcert
