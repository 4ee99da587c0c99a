#include "adrcert/model/plant.h"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "adrcert/model/valid_ranges.h"
#include "common/check.h"

namespace adrcert {

using internal::Fail;
using internal::Num;

Plant MakePlant(const Eigen::MatrixXd& B, const Eigen::VectorXd& T) { return {B, B, T}; }

double ConditionNumber(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const auto& s = svd.singularValues();
  const double smin = s(s.size() - 1);
  if (!(smin > 0.0)) return std::numeric_limits<double>::infinity();
  return s(0) / smin;
}

static void CheckInputMatrix(const Eigen::MatrixXd& M, int n, const char* field) {
  internal::CheckMatrixSize(M, n, n, field);
  internal::CheckMatrixRange(M, field, ranges::kInputMatrixEntry);
  const double norm =
      M.norm() == 0.0 ? 0.0 : Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues()(0);
  if (!(norm >= ranges::kMinInputMatrixNorm))
    Fail(field, "a matrix of norm " + Num(norm),
         "a matrix of 2-norm >= " + Num(ranges::kMinInputMatrixNorm) + " (valid range)");
  const double cond = ConditionNumber(M);
  if (!(cond <= kMaxInputMatrixCondition))
    Fail(field,
         std::isfinite(cond) ? "a matrix with condition number " + Num(cond)
                             : std::string("a singular matrix"),
         "a non-singular matrix with condition number <= " + Num(kMaxInputMatrixCondition));
}

void ValidatePlant(const Plant& plant) {
  const int n = plant.n();
  if (n < 1 || plant.B.cols() != n)
    Fail("plant.B", "a " + internal::Size(plant.B.rows(), plant.B.cols()) + " matrix",
         "a non-empty square n x n matrix");
  CheckInputMatrix(plant.B, n, "plant.B");
  CheckInputMatrix(plant.B_model, n, "plant.B_model");
  internal::CheckVectorSize(plant.T, n, "plant.T");
  internal::CheckVectorRange(plant.T, "plant.T", ranges::kTimeConstant);
}

}  // namespace adrcert
