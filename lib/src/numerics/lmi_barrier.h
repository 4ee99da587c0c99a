#pragma once
// Internal: a small dense primal barrier method for linear objectives over affine LMIs,
//   minimize cᵀy  subject to  F_b(y) = F_b0 + Σ_k y_k F_bk ≻ 0  (every block b),
// path-following on t·cᵀy − Σ_b log det F_b(y) with damped Newton steps (Boyd &
// Vandenberghe, Convex Optimization, 2004, §11.3 and §11.4 phase one). Meant for the few
// tens of variables of the invariant-ellipsoid bound; the result is a candidate that the
// caller re-verifies, never a certificate by itself. Not installed.

#include <Eigen/Core>
#include <vector>

namespace adrcert::internal {

struct AffineLmiBlock {
  Eigen::MatrixXd F0;               ///< constant term (symmetric).
  std::vector<Eigen::MatrixXd> Fk;  ///< one symmetric matrix per variable (same size as F0).
};

struct LmiProblem {
  std::vector<AffineLmiBlock> blocks;
  Eigen::VectorXd c;  ///< objective; its size is the number of variables.
};

struct LmiSolution {
  bool feasible = false;   ///< y strictly feasible (every block's Cholesky succeeded).
  bool converged = false;  ///< the barrier gap (Σ block sizes)/t fell below the tolerance.
  Eigen::VectorXd y;
  double objective = 0.0;
  int newton_steps = 0;
};

/// Starts at y0 when it is strictly feasible, else runs phase one (F_b(y) + sI ≻ 0,
/// minimize s, stopped as soon as s < 0). `relative_gap`: stop when the barrier's duality
/// gap is below relative_gap·max(|cᵀy|, objective_floor).
LmiSolution SolveLmi(const LmiProblem& problem, const Eigen::VectorXd& y0,
                     double relative_gap = 1e-7, double objective_floor = 0.0,
                     int max_newton_steps = 400);

/// Cholesky-based test F_b(y) ≻ 0 for every block (symmetrized).
bool LmiStrictlyFeasible(const LmiProblem& problem, const Eigen::VectorXd& y);

}  // namespace adrcert::internal
