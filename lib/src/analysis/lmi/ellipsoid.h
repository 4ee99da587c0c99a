#pragma once
// Internal: the LMI of the invariant-ellipsoid peak bound (docs/theory.md §12,
// value_bound.cc, EllipsoidPeakBound) at a fixed normalized decay rate a. Not installed.

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "numerics/sdp/sdp.h"

namespace adrcert::internal {

/// minimize c Q cᵀ over Q (its upper triangle) and μ (one per input) subject to, at every
/// vertex A_v, −[A_v Q + Q A_vᵀ + aQ, G; Gᵀ, −diag μ] ≻ 0, Q ≻ 0, a − Σμ > 0 and
/// trace_cap − tr Q > 0.
struct EllipsoidLmi {
  int N = 0, m = 0;
  std::vector<std::pair<int, int>> pairs;  ///< Q's entries (i ≤ j)
  SdpProblem problem;

  EllipsoidLmi(const std::vector<Eigen::MatrixXd>& A, const Eigen::MatrixXd& G,
               const Eigen::VectorXd& c, double a, double trace_cap);
  [[nodiscard]] Eigen::VectorXd ToY(const Eigen::MatrixXd& Q, const Eigen::VectorXd& mu) const;
  [[nodiscard]] Eigen::MatrixXd Q(const Eigen::VectorXd& y) const;
};

}  // namespace adrcert::internal
