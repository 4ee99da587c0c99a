#pragma once
// Internal: the frequency-domain side of the Kalman–Yakubovich–Popov lemma for one scalar
// input, used where a block-diagonal Lyapunov certificate has one scalar block (the robust
// edge of analysis/robust_certified_edge.cc). For A (N×N) Hurwitz, b, c ∈ ℝᴺ and
// H(s) = cᵀ(sI − A)⁻¹b, the LMI
//   [ AᵀP + PA   Pb + c ]
//   [ (Pb + c)ᵀ   −r    ]  ≺ 0                                              (KYP)
// has a symmetric solution P iff 2 Re H(jν) < r for every ν ∈ ℝ ∪ {∞} (Rantzer, "On the
// Kalman–Yakubovich–Popov lemma", Systems & Control Letters 28, 1996; the strict form with A
// Hurwitz); every solution is then ≻ 0 (AᵀP + PA ≺ 0). Here: sup_ν Re H(jν) by the level-set
// iteration of Boyd & Balakrishnan (Systems & Control Letters 15, 1990: the imaginary-axis
// eigenvalues of a Hamiltonian-type matrix are the ν where Re H(jν) crosses the level), and
// a solution P from the stabilizing solution of the Riccati equation
//   AᵀP + PA + (Pb + c)(Pb + c)ᵀ/r + qI = 0,
// whose Schur complement makes (KYP) hold with −qI in place of the upper-left block. Results
// are candidates: the caller verifies. Not installed.

#include <Eigen/Core>
#include <optional>

namespace adrcert::internal {

/// Re H(jν) for H(s) = cᵀ(sI − A)⁻¹b (from the Hessenberg form of A: O(N²) per ν after an
/// O(N³) reduction, which SupRealPart and PeakGainSquared share over their grids).
double RealPartAt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& c,
                  double nu);

struct RealPartPeak {
  bool ok = false;     ///< A Hurwitz and the iteration ended (no level crossing above `value`).
  double value = 0.0;  ///< sup over finite ν ≥ 0 of Re H(jν) (attained at `nu`; a lower bound).
  double nu = 0.0;
  int iterations = 0;
  /// max over the frequency grid of |(jνI − A)⁻¹b|² (PeakGainSquared's value, from the same
  /// resolvents; 0 when A is not Hurwitz).
  double peak_gain_squared = 0.0;
};

/// sup_{ν ≥ 0} Re H(jν) by a frequency grid (10 points a decade over the spectrum of A, the
/// imaginary parts of its eigenvalues) refined by the level-set iteration to a relative
/// 1e-12. ok = false when A is not Hurwitz (by its eigenvalues) or the iteration did not settle.
RealPartPeak SupRealPart(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                         const Eigen::VectorXd& c);

/// The stabilizing solution P of AᵀP + PA + (Pb + c)(Pb + c)ᵀ/r + Q = 0 (r > 0, Q ⪰ 0; the
/// header comment's qI) from the stable invariant subspace of its Hamiltonian (`stable` =
/// false: the anti-stabilizing one, from the unstable subspace); std::nullopt when an
/// eigenvalue lies within 1e-10‖H‖ of the imaginary axis (a level crossing: the frequency
/// condition with Q fails), the subspace does not have dimension N, or P is not finite.
std::optional<Eigen::MatrixXd> KypRiccati(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                          const Eigen::VectorXd& c, double r,
                                          const Eigen::MatrixXd& Q, bool stable = true);

/// A weight Q for KypRiccati that keeps its solution away from the extreme points a scalar qI
/// gives: Q = q_small·Π + q_big·(I − Π), Π the orthogonal projector onto span{Re x(jν*),
/// Im x(jν*)} (x(jν) = (jνI − A)⁻¹b, ν* the peak of Re H, `nu_star`), the directions in which
/// every solution's KYP matrix is nearly singular near the level anyway, and q_big the largest
/// value with x(jν)ᴴQx(jν) ≤ fraction·(r/2 − Re H(jν)) on SupRealPart's grid (at least
/// q_small). With qI the KYP matrix has N − 1 eigenvalues of order q; with this Q only two
/// stay that small. A candidate: between grid points the frequency condition with Q may fail
/// (KypRiccati then has no solution) and the caller verifies what it gets. std::nullopt when
/// A is not Hurwitz.
std::optional<Eigen::MatrixXd> ShapedKypWeight(const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
                                               const Eigen::VectorXd& c, double r, double nu_star,
                                               double q_small, double fraction);

/// max over SupRealPart's frequency grid of |(jνI − A)⁻¹b|² (an estimate of the peak: it
/// sizes q in KypRiccati).
double PeakGainSquared(const Eigen::MatrixXd& A, const Eigen::VectorXd& b);

}  // namespace adrcert::internal
