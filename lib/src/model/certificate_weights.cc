#include "adrcert/model/certificate_weights.h"

#include <Eigen/Cholesky>

#include "adrcert/model/plant.h"
#include "adrcert/model/valid_ranges.h"
#include "adrcert/numerics/positive_definite.h"
#include "common/check.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;

void CheckWeight(const MatrixXd& Q, int size, const char* field) {
  internal::CheckMatrixSize(Q, size, size, field);
  internal::CheckMatrixRange(Q, field, ranges::kWeightEntry);
  const double asym = (Q - Q.transpose()).norm();
  if (asym > 1e-12 * Q.norm())
    internal::Fail(field, "a matrix with ||Q - Q^T|| / ||Q|| = " + internal::Num(asym / Q.norm()),
                   "a symmetric matrix");
  Eigen::LLT<MatrixXd> llt(Q);
  if (llt.info() != Eigen::Success)
    internal::Fail(field,
                   "a matrix with smallest eigenvalue " + internal::Num(SymmetricLambdaMin(Q)),
                   "a positive definite matrix");
  if (const double cond = ConditionNumber(Q); !(cond <= ranges::kMaxWeightCondition))
    internal::Fail(field, "a matrix with condition number " + internal::Num(cond),
                   "condition number <= " + internal::Num(ranges::kMaxWeightCondition));
}

}  // namespace

CertificateWeights IdentityWeights(int n) {
  return {MatrixXd::Identity(2 * n, 2 * n), MatrixXd::Identity(3 * n, 3 * n)};
}

void ValidateWeights(const CertificateWeights& w, int n) {
  CheckWeight(w.Qc, 2 * n, "certificate.Qc");
  CheckWeight(w.Qo, 3 * n, "certificate.Qo");
}

}  // namespace adrcert
