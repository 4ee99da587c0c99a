#include "adrcert/model/scaling.h"

#include <cmath>

#include "common/check.h"

namespace adrcert {

Eigen::MatrixXd Delta(int m, double alpha, int n) {
  if (m < 1) internal::Fail("m", std::to_string(m), "m >= 1");
  if (n < 1) internal::Fail("n", std::to_string(n), "n >= 1");
  internal::CheckPositive(alpha, "alpha");
  Eigen::VectorXd d(m * n);
  for (int k = 0; k < m; ++k) d.segment(k * n, n).setConstant(std::pow(alpha, m - 1 - k));
  return d.asDiagonal();
}

// S = diag(I, (κω)⁻¹I, I, ω⁻¹I, ω⁻²I, I), docs/theory.md §4.
Eigen::VectorXd ErrorScalingDiagonal(int n, double omega, double kappa) {
  internal::CheckPositive(omega, "omega");
  internal::CheckPositive(kappa, "kappa");
  Eigen::VectorXd s(6 * n);
  const double f[6] = {1.0, 1.0 / (kappa * omega), 1.0, 1.0 / omega, 1.0 / (omega * omega), 1.0};
  for (int k = 0; k < 6; ++k) s.segment(k * n, n).setConstant(f[k]);
  return s;
}

}  // namespace adrcert
