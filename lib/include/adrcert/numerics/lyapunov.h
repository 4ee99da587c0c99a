#pragma once
/// @file lyapunov.h
/// Continuous Lyapunov equation  Hᵀ P + P H = −Q  (eq:general:Lyapunov equation in the
/// corrected form of docs/theory.md §5; the paper prints P Hᵀ + H P = −Q).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace adrcert {

struct LyapunovSolution {
  Eigen::MatrixXd P;         ///< the symmetric solution.
  double relative_residual;  ///< ‖HᵀP + PH + Q‖_F / ‖Q‖_F (0 when Q = 0).
};

/// Solves Hᵀ P + P H = −Q by the Bartels–Stewart algorithm (Bartels & Stewart, CACM 15(9),
/// 1972; as in SLICOT SB03MD): real Schur form H = U S Uᵀ, then the quasi-triangular
/// equation Sᵀ X + X S = −Uᵀ Q U by 1×1 / 2×2 blocks, P = U X Uᵀ. No eigendecomposition is
/// used, so repeated eigenvalues (the bandwidth tuning's triple pole) are handled.
///
/// A unique solution exists iff λi(H) + λj(H) ≠ 0 for all eigenvalue pairs; when H is
/// Hurwitz and Q ≻ 0, P ≻ 0.
/// @throws std::invalid_argument if H is not square, Q is not of the same size, Q is not
///         symmetric (to 1e-12 relative), an entry is not finite, or some |λi + λj| is
///         below 1e3·ε·‖H‖_F (no unique solution at working precision).
LyapunovSolution SolveContinuousLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& H,
                                         const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// SolveContinuousLyapunov with its first step (the real Schur form of H and the solvability
/// check) done once, for several right-hand sides: iterative refinement solves for the
/// residual with the same H. Solve(Q) gives what SolveContinuousLyapunov(H, Q) gives.
/// @throws std::invalid_argument (constructor) if H is not square, has a non-finite entry or
///         some |λi + λj| is below 1e3·ε·‖H‖_F; (Solve) if Q is not of H's size, not
///         symmetric or not finite.
class ContinuousLyapunovSolver {
 public:
  explicit ContinuousLyapunovSolver(const Eigen::Ref<const Eigen::MatrixXd>& H);
  /// The same without the exception for the one outcome a caller may expect: empty where
  /// some |λi + λj| is below 1e3·ε·‖H‖_F (no unique solution at working precision).
  /// @throws std::invalid_argument if H is not square or has a non-finite entry.
  static std::optional<ContinuousLyapunovSolver> TryFactor(
      const Eigen::Ref<const Eigen::MatrixXd>& H);
  LyapunovSolution Solve(const Eigen::Ref<const Eigen::MatrixXd>& Q) const;

 private:
  struct Unchecked {};
  ContinuousLyapunovSolver(const Eigen::Ref<const Eigen::MatrixXd>& H, Unchecked);
  // The first pair (i, j) with |λi + λj| ≤ 1e3·ε·‖H‖_F, as "a+bi and c+di"; empty if none.
  std::string SingularPair() const;

  Eigen::MatrixXd H_, S_, U_;                                  // H = U S Uᵀ
  std::vector<std::pair<Eigen::Index, Eigen::Index>> blocks_;  // (start, size) of S's blocks
};

/// Solves the Stein (discrete Lyapunov) equation Aᵀ P A − P = −Q through the Cayley
/// transform H = (A − I)(A + I)⁻¹, which maps the open unit disc onto the open left
/// half-plane: Aᵀ P A − P = −Q ⟺ Hᵀ P + P H = −2 (A + I)⁻ᵀ Q (A + I)⁻¹ (substitute
/// A = (I + H)(I − H)⁻¹ and I − H = 2(A + I)⁻¹), solved by SolveContinuousLyapunov.
/// `relative_residual` is ‖AᵀPA − P + Q‖_F / ‖Q‖_F of the original equation. When A is
/// Schur stable (every |λ| < 1) and Q ≻ 0, P ≻ 0.
/// @throws std::invalid_argument if A is not square, Q not of its size or symmetric, an
///         entry is not finite, A + I is singular to working precision (an eigenvalue at −1),
///         or λi λj ≈ 1 for some pair (no unique solution).
LyapunovSolution SolveDiscreteLyapunov(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                       const Eigen::Ref<const Eigen::MatrixXd>& Q);

}  // namespace adrcert
