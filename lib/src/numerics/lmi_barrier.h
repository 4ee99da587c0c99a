#pragma once
// Internal: a small dense primal barrier method for linear objectives over affine LMIs,
//   minimize cᵀy  subject to  F_b(y) = F_b0 + Σ_k y_k F_bk ≻ 0  (every block b),
// path-following on t·cᵀy − Σ_b log det F_b(y) with damped Newton steps (Boyd &
// Vandenberghe, Convex Optimization, 2004, §11.3 and §11.4 phase one). Meant for the few
// tens of variables of the invariant-ellipsoid bound; the result is a candidate that the
// caller re-verifies, never a certificate by itself. Not installed.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

namespace adrcert::internal {

/// coef·(z_x z_yᵀ + z_y z_xᵀ) for columns x, y of AffineLmiBlock::Z.
struct LowRankTerm {
  int x = 0, y = 0;
  double coef = 1.0;
};

struct AffineLmiBlock {
  Eigen::MatrixXd F0;               ///< constant term (symmetric).
  std::vector<Eigen::MatrixXd> Fk;  ///< one symmetric matrix per variable (same size as F0).
  /// Optional low-rank form of the Fk, used for the Newton derivatives when set (one term
  /// list per variable): Fk = Σ_terms coef·(z_x z_yᵀ + z_y z_xᵀ). With W = L⁻¹Fk L⁻ᵀ the
  /// gradient and Hessian entries come from the Gram matrix of L⁻¹Z: tr W = 2Σ coef·ẑ_x·ẑ_y,
  /// ⟨W_k, W_l⟩ = 2ΣΣ c c'[(ẑ_x·ẑ_x')(ẑ_y·ẑ_y') + (ẑ_x·ẑ_y')(ẑ_y·ẑ_x')] — O(N²r + r²N)
  /// per block instead of O(K N³) (Lyapunov-type blocks have r = 2N).
  Eigen::MatrixXd Z;
  std::vector<std::vector<LowRankTerm>> terms;
};

/// −(BA + AᵀB) for the symmetric basis matrix B = e_ie_jᵀ + e_je_iᵀ (e_ie_iᵀ for i = j): the
/// Lyapunov block's F_k for entry (i, j) of P. BA has A's row j in row i and its row i in row
/// j, and AᵀB = (BA)ᵀ: the products' exact entries, without two N³ products per variable.
Eigen::MatrixXd LyapunovBasisTerm(const Eigen::MatrixXd& A, int i, int j);

/// The low-rank form of a Lyapunov-type block F(P) = −(PA + AᵀP), with the margin of
/// F − ε·Diag(F) (ε = eps): variable k < entries.size() is the symmetric entry (i, j) of P.
/// With Z = [I, Aᵀ] (columns e_l, a_l = Aᵀe_l) that entry gives −(e_i a_jᵀ + a_j e_iᵀ)
/// − (e_j a_iᵀ + a_i e_jᵀ), rank ≤ 4, and the margin +2ε(A_ji e_ie_iᵀ + A_ij e_je_jᵀ) (its
/// terms left out where the coefficient is zero). Sets b.Z and b.terms (resized to
/// `variables`; the terms of the other variables are left to the caller).
void SetLyapunovTerms(const Eigen::MatrixXd& A, const std::vector<std::pair<int, int>>& entries,
                      double eps, int variables, AffineLmiBlock& b);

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
  bool stopped = false;  ///< `stop` accepted an iterate.
  /// When converged: 2m/t, a bound on cᵀy − min (the central-path gap, doubled for the
  /// inexact centering); +∞ otherwise.
  double gap_bound = std::numeric_limits<double>::infinity();
};

/// Starts at y0 when it is strictly feasible, else runs phase one (F_b(y) + sI ≻ 0,
/// minimize s, stopped as soon as s < 0). `relative_gap`: stop when the barrier's duality
/// gap is below relative_gap·max(|cᵀy|, objective_floor). c = 0 is a feasibility problem:
/// the first strictly feasible y is returned. `stop` (optional) ends the path following at
/// the first iterate it accepts (LmiSolution::stopped). `centering_decrement`: each
/// centering ends at Newton decrement λ² below it (a point counts as central, for the gap
/// bounds, at λ² < 1e-3; a looser value saves Newton steps when only a sign is wanted) —
/// computed, or proved by the pure Newton step taken below λ² = 0.15², after which
/// λ² ≤ (λ/(1 − λ))⁴ (self-concordance). Systems of ≥ kBlockedCholeskyMinSize variables whose
/// Hessian no longer factors take, far from the centre, the regularized direction
/// (damped_newton.h, SolveRegularizedNewtonSystem), else the square-root solve,
/// preconditioned conjugate gradients from the last QR when they converge.
/// `initial_gap` (> 0): y0 is known to lie within about that of the optimum in cᵀy, and the
/// path starts at t = m/initial_gap instead of m/|cᵀy0| (a warm start is not thrown back).
/// `exact_line_search`: the path's Newton steps take the exact minimizer along the direction
/// (lmi_barrier.cc, ExactLineStep) instead of the damped length — far fewer steps from a
/// start near the boundary, where the damped phase crawls; off by default: on the
/// robust margin problems it reaches the analytic centre too quickly, and their stop at the
/// first positive margin, which the slower damped path meets on its way, then comes later.
LmiSolution SolveLmi(const LmiProblem& problem, const Eigen::VectorXd& y0,
                     double relative_gap = 1e-7, double objective_floor = 0.0,
                     int max_newton_steps = 400,
                     const std::function<bool(const Eigen::VectorXd&)>& stop = {},
                     double centering_decrement = 1e-9, double initial_gap = 0.0,
                     bool exact_line_search = false);

/// h(s) = log det(I + sT) for a symmetric tridiagonal T (diagonal a, subdiagonal b, of
/// length a.size() − 1): adds h'(s) to h1 and h''(s) to h2 in O(a.size()); false outside the
/// domain (I + sT not positive definite). The exact line search of SolveLmi.
bool AddTridiagonalLogDet(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double s, double& h1,
                          double& h2);

/// Cholesky-based test F_b(y) ≻ 0 for every block (symmetrized).
bool LmiStrictlyFeasible(const LmiProblem& problem, const Eigen::VectorXd& y);

}  // namespace adrcert::internal
