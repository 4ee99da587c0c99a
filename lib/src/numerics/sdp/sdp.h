#pragma once
// Internal: the one SDP layer. Every semidefinite program of the library is an SdpProblem
//   minimize cᵀy  subject to  F_b(y) = F_b0 + Σ_k y_k F_bk ≻ 0  (every block b),
// solved by an SdpSolver — the barrier method (barrier.h, the default) or DSDP (dsdp.h,
// optional, the tests' independent cross-check) — with SdpOptions in and an SdpSummary out.
// A solver's answer is a candidate that the caller re-verifies, never a certificate by
// itself. The LMI builders (Lyapunov-type blocks, robust vertices, the invariant ellipsoid)
// fill these types. Not installed.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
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

/// minimize cᵀy subject to every block F_b(y) ≻ 0. c = 0 is a feasibility problem.
struct SdpProblem {
  std::vector<AffineLmiBlock> blocks;
  Eigen::VectorXd c;  ///< objective; its size is the number of variables.
};

/// How a solve ended.
enum class SdpTermination {
  kConverged,       ///< the duality-gap target was met (gap_bound holds).
  kStopped,         ///< SdpOptions::stop accepted an iterate.
  kFeasiblePoint,   ///< a feasibility problem (c = 0): the first strictly feasible y.
  kIterationLimit,  ///< the step or iteration budget ran out.
  kInfeasible,      ///< no strictly feasible point was found.
  kSolverFailure,   ///< the solver failed numerically (see message).
  kNotAvailable,    ///< the solver is not built in.
  kCancelled,       ///< SdpOptions::cancel returned true (the caller's time budget).
};
/// "converged", "stopped", "feasible_point", "iteration_limit", "infeasible",
/// "solver_failure", "not_available", "cancelled".
std::string_view ToString(SdpTermination t);

/// The barrier's step length along a Newton direction Δ of the centering.
enum class SdpLineSearch {
  /// 1/(1 + λ), then halved until the Armijo test holds: inside the domain by
  /// self-concordance, but short far from the centre.
  kDamped,
  /// The full step first, then halved until the Armijo test holds (Boyd & Vandenberghe,
  /// Convex Optimization, 2004, §9.5.2 backtracking with β = 1/2): fewer steps where the
  /// start is far from the central path (the robust margin problem's first centerings).
  kBacktracking,
  /// The minimizer along Δ (barrier.cc, ExactLineStep).
  kExact,
};

struct SdpOptions {
  /// Stop when the duality gap is below relative_gap·max(|cᵀy|, objective_floor).
  double relative_gap = 1e-7;
  double objective_floor = 0.0;
  int max_iterations = 400;  ///< Newton steps (barrier) or iterations (DSDP).
  /// Barrier only: ends the path following at the first iterate it accepts (kStopped).
  std::function<bool(const Eigen::VectorXd&)> stop;
  /// Barrier only: polled before each Newton step (phase one's included); once it returns
  /// true the solve ends there (kCancelled, the last iterate in y, nothing proved). May be
  /// empty.
  std::function<bool()> cancel;
  /// Barrier only: each centering ends at Newton decrement λ² below it (a point counts as
  /// central, for the gap bounds, at λ² < 1e-3; a looser value saves Newton steps when only a
  /// sign is wanted).
  double centering_decrement = 1e-9;
  /// Barrier only (> 0): y0 lies within about this of the optimum in cᵀy; the path starts at
  /// t = m/initial_gap instead of m/|cᵀy0| (a warm start is not thrown back).
  double initial_gap = 0.0;
  /// Barrier only: how a centering's Newton step chooses its length (SdpLineSearch).
  SdpLineSearch line_search = SdpLineSearch::kDamped;
};

struct SdpSummary {
  SdpTermination termination = SdpTermination::kInfeasible;
  bool feasible = false;  ///< y strictly feasible (every block's Cholesky succeeded).
  Eigen::VectorXd y;      ///< the last iterate (empty when the solver produced none).
  double objective = 0.0;  ///< cᵀy.
  /// When converged: a bound on cᵀy − min (barrier: 2m/t, the central-path gap doubled for
  /// the inexact centering; DSDP: its relative gap times max(1, |cᵀy|)); +∞ otherwise.
  double gap_bound = std::numeric_limits<double>::infinity();
  int iterations = 0;   ///< Newton steps (barrier) or iterations (DSDP).
  std::string message;  ///< how it ended, for notes.
  [[nodiscard]] bool converged() const { return termination == SdpTermination::kConverged; }
  [[nodiscard]] bool stopped() const { return termination == SdpTermination::kStopped; }
  [[nodiscard]] bool cancelled() const { return termination == SdpTermination::kCancelled; }
};

/// An SDP solver. Solve starts at y0 where the solver can use a start (the barrier: when
/// strictly feasible, else after a phase one).
class SdpSolver {
 public:
  virtual ~SdpSolver() = default;
  virtual SdpSummary Solve(const SdpProblem& problem, const Eigen::VectorXd& y0,
                           const SdpOptions& options) = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
};

}  // namespace adrcert::internal
