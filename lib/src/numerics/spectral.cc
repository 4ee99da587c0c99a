#include "adrcert/numerics/spectral.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "common/check.h"

namespace adrcert {

namespace {
void CheckSquareFinite(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (A.rows() != A.cols() || A.rows() == 0)
    internal::Fail("A", "a " + internal::Size(A.rows(), A.cols()) + " matrix",
                   "a non-empty square matrix");
  if (!A.allFinite()) internal::Fail("A", "a matrix with non-finite entries", "finite entries");
}
}  // namespace

// Parlett & Reinsch (1969) balancing with radix 2, as in LAPACK DGEBAL ('S', no permutation).
Eigen::MatrixXd Balance(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  Eigen::VectorXd d;
  return Balance(A, &d);
}

Eigen::MatrixXd Balance(const Eigen::Ref<const Eigen::MatrixXd>& A, Eigen::VectorXd* d) {
  Eigen::MatrixXd B = A;
  const Eigen::Index N = B.rows();
  *d = Eigen::VectorXd::Ones(N);
  constexpr double kRadix = 2.0, kRadix2 = 4.0;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool converged = true;
    for (Eigen::Index i = 0; i < N; ++i) {
      const double c = B.col(i).cwiseAbs().sum() - std::abs(B(i, i));
      const double r = B.row(i).cwiseAbs().sum() - std::abs(B(i, i));
      if (c == 0.0 || r == 0.0) continue;
      double g = r / kRadix, f = 1.0, cc = c;
      const double s = c + r;
      while (cc < g) {
        f *= kRadix;
        cc *= kRadix2;
      }
      g = r * kRadix;
      while (cc > g) {
        f /= kRadix;
        cc /= kRadix2;
      }
      if ((cc + r) / f < 0.95 * s) {
        converged = false;
        B.row(i) /= f;
        B.col(i) *= f;
        (*d)[i] *= f;
      }
    }
    if (converged) break;
  }
  return B;
}

Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  CheckSquareFinite(A);
  Eigen::EigenSolver<Eigen::MatrixXd> es(Balance(A), /*computeEigenvectors=*/false);
  return es.eigenvalues();
}

double SpectralAbscissa(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  return Eigenvalues(A).real().maxCoeff();
}

}  // namespace adrcert
