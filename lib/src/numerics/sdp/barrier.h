#pragma once
// Internal: the SDP layer's barrier method (sdp.h): a dense primal barrier method for
//   minimize cᵀy  subject to  F_b(y) = F_b0 + Σ_k y_k F_bk ≻ 0  (every block b),
// path-following on t·cᵀy − Σ_b log det F_b(y) with damped Newton steps (Boyd &
// Vandenberghe, Convex Optimization, 2004, §11.3 and §11.4 phase one), and the builders of
// Lyapunov-type blocks. The result is a candidate that the caller re-verifies, never a
// certificate by itself. Not installed.

#include <Eigen/Core>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "sdp.h"

namespace adrcert::internal {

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

/// The barrier method. It owns its work buffers (~MBs for the library's largest problems,
/// sized by the first solve and reused by the next): keep one solver for a sequence of
/// solves. A solve from inside another solve's `stop` callback on the same solver takes
/// buffers of its own. Not thread-safe: one solver per thread.
///
/// Solve starts at y0 when it is strictly feasible, else runs phase one (F_b(y) + sI ≻ 0,
/// minimize s, stopped as soon as s < 0). A feasibility problem (c = 0) ends at the first
/// strictly feasible y. Each centering's end is computed, or proved by the pure Newton step
/// taken below λ² = 0.15², after which λ² ≤ (λ/(1 − λ))⁴ (self-concordance). Systems of
/// ≥ kBlockedCholeskyMinSize variables whose Hessian no longer factors take, far from the
/// centre, the regularized direction (damped_newton.h, SolveRegularizedNewtonSystem), else the
/// square-root solve, preconditioned conjugate gradients from the last QR when they converge.
/// With SdpLineSearch::kExact the robust margin problems reach the analytic centre
/// too quickly: their stop at the first positive margin, which the slower damped path meets
/// on its way, then comes later (off by default).
class BarrierSdpSolver final : public SdpSolver {
 public:
  BarrierSdpSolver();
  ~BarrierSdpSolver() override;
  BarrierSdpSolver(const BarrierSdpSolver&) = delete;
  BarrierSdpSolver& operator=(const BarrierSdpSolver&) = delete;
  SdpSummary Solve(const SdpProblem& problem, const Eigen::VectorXd& y0,
                   const SdpOptions& options) override;
  [[nodiscard]] std::string_view name() const override { return "barrier"; }

  struct Workspace;

 private:
  std::unique_ptr<Workspace> workspace_;
};

/// h(s) = log det(I + sT) for a symmetric tridiagonal T (diagonal a, subdiagonal b, of
/// length a.size() − 1): adds h'(s) to h1 and h''(s) to h2 in O(a.size()); false outside the
/// domain (I + sT not positive definite). The barrier's exact line search.
bool AddTridiagonalLogDet(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double s, double& h1,
                          double& h2);

/// Cholesky-based test F_b(y) ≻ 0 for every block (symmetrized).
bool LmiStrictlyFeasible(const SdpProblem& problem, const Eigen::VectorXd& y);

}  // namespace adrcert::internal
