#pragma once
/// @file verified.h
/// Decisions that account for every rounding error of the double-precision computation
/// behind them, so that "yes" and "no" are proofs about the given floating-point matrix and
/// everything else is "undecided".
///
/// Positive definiteness: Cholesky of D A D − cI in floating point, D a power-of-2 diagonal
/// scaling (exact), c a shift that exceeds the factorization's backward error
/// (Demmel 1989; Higham, "Accuracy and Stability of Numerical Algorithms", 2002, Thm 10.3:
/// LLᵀ = Ã + ΔA, |ΔA| ≤ γ_{N+1}|L||Lᵀ|) and the rounding of the shift — the sufficient test of
/// Rump, "Verification of positive definiteness", BIT 46 (2006). Success proves A ≻ 0.
///
/// Hurwitz stability: by the inertia theorem of Ostrowski & Schneider (1962), if
/// MᵀP + PM ≺ 0 for a symmetric P then M has no eigenvalue on the imaginary axis and as many
/// eigenvalues in the open right half-plane as P has negative eigenvalues. P solves the
/// Lyapunov equation MᵀP + PM = −I of the balanced M (Bartels–Stewart); the inequality is
/// verified with an entrywise bound on the rounding of the product, then P ≻ 0 proves M
/// Hurwitz, and a vector x with xᵀPx < 0 (with its rounding bound) proves M unstable.

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "adrcert/common/outcome.h"
#include "adrcert/numerics/enclosure.h"
#include "adrcert/numerics/interval_search.h"

namespace adrcert {

/// The unit roundoff u = 2⁻⁵³ of double precision.
inline constexpr double kUnitRoundoff = 1.1102230246251565e-16;
/// γ_k = k u / (1 − k u) (Higham 2002, §3.4), doubled for the rounding of its own use: the
/// factor bounding the relative error of a k-term dot product.
constexpr double RoundingGamma(double k) {
  return 2.0 * k * kUnitRoundoff / (1.0 - k * kUnitRoundoff);
}

/// Whether A − E ≻ 0 is proved for every symmetric E with |E| ≤ F entrywise (A symmetric,
/// F ≥ 0 the uncertainty of A's entries; empty F: A exactly as given). False means "not
/// proved", not "indefinite".
/// @throws std::invalid_argument if A is not square and symmetric or F has another size.
bool VerifiedPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& A,
                              const Eigen::Ref<const Eigen::MatrixXd>& F = Eigen::MatrixXd());

/// A proved lower bound c on λ_min(A − E) for every symmetric |E| ≤ F (A symmetric): the
/// double estimate λ̂ lowered by the uncertainty and rounding until (A − cI) is proved
/// positive definite; empty when no c > 0 can be proved (then λ_min may be ≤ 0 or lost in
/// round-off).
/// @throws std::invalid_argument on the conditions of VerifiedPositiveDefinite.
std::optional<double> VerifiedPositiveLambdaMin(
    const Eigen::Ref<const Eigen::MatrixXd>& A,
    const Eigen::Ref<const Eigen::MatrixXd>& F = Eigen::MatrixXd());
/// A proved lower bound c > 0 on the smallest generalized eigenvalue of Q x = μ P x
/// (Q, P symmetric, P ≻ 0 proved): Q − cP ≻ 0 proved, the rounding of forming it bounded;
/// c starts at the double estimate and backs off until the proof holds. Empty when P ≻ 0 or
/// a positive c cannot be proved.
/// @throws std::invalid_argument if the sizes differ or the matrices are not symmetric.
std::optional<double> VerifiedGeneralizedLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                                   const Eigen::Ref<const Eigen::MatrixXd>& P);
/// A proved upper bound on λ_max(A) for symmetric A (exactly as given).
double VerifiedLambdaMaxUpperBound(const Eigen::Ref<const Eigen::MatrixXd>& A);

/// A Hurwitz decision for a real square matrix.
struct HurwitzVerdict {
  enum class Decision {
    kStable,     ///< proved: MᵀP + PM ≺ 0 and P ≻ 0 (every eigenvalue has Re < 0).
    kUnstable,   ///< proved: MᵀP + PM ≺ 0 and xᵀPx < 0 for some x (an eigenvalue has Re > 0).
    kUndecided,  ///< neither could be proved in double precision (an eigenvalue on or within
                 ///< rounding of the imaginary axis, or a Lyapunov equation without a usable
                 ///< solution).
  };
  Decision decision = Decision::kUndecided;
  [[nodiscard]] bool stable() const { return decision == Decision::kStable; }
  [[nodiscard]] bool unstable() const { return decision == Decision::kUnstable; }
};
/// "stable", "unstable", "undecided".
std::string_view ToString(HurwitzVerdict::Decision d);

/// The verdict as an interval search's verified predicate (interval_search.h).
inline Verdict AsVerified(const HurwitzVerdict& v) {
  return v.stable() ? Verdict::kProved : v.unstable() ? Verdict::kRefuted : Verdict::kUndecided;
}

/// The outcome of a stability decision made by `method` (e.g. kHurwitzMethod): stable is
/// proved, unstable refuted, anything else undecided (and decided_by empty).
Outcome StabilityOutcome(HurwitzVerdict::Decision d, std::string_view method);

/// The name of the method behind VerifyHurwitz's decisions (reported in JSON).
inline constexpr std::string_view kHurwitzMethod = "lyapunov_inertia";

/// Proves M Hurwitz or not Hurwitz, or says undecided. Cost: one balancing, one Lyapunov
/// solve, three N×N products, two Cholesky factorizations (and one symmetric eigensolve when
/// unstable).
/// @throws std::invalid_argument if M is not square or not finite.
HurwitzVerdict VerifyHurwitz(const Eigen::Ref<const Eigen::MatrixXd>& M);
/// The decision for every matrix of the box M at once (enclosure.h): one P with
/// ÃᵀP + PÃ ≺ 0 proved for every |Ã − M.mid| ≤ M.rad (the perturbation bounded entrywise by
/// Rᵀ|P| + |P|R), so that kStable proves every matrix of the box Hurwitz and kUnstable proves
/// none of them is (docs/theory.md §13).
/// @throws std::invalid_argument if M is not square, or its midpoint or radius not finite.
HurwitzVerdict VerifyHurwitz(const EnclosedMatrix& M);

/// Whether −(ÃᵀP + PÃ) ≻ 0 is proved for every matrix Ã of the box M (P symmetric, of M's
/// size): the Lyapunov decrease of a given P, the rounding and the box accounted for. With
/// P ≻ 0 proved as well, every matrix of the box — and every convex combination of such
/// boxes' matrices (the vertices of a multi-affine family) — is Hurwitz.
bool VerifiedLyapunovDecrease(const Eigen::Ref<const Eigen::MatrixXd>& P, const EnclosedMatrix& M);
/// The same for every symmetric P̃ with |P̃ − P| ≤ P_rad entrywise (a P known only within the
/// rounding of its own computation, e.g. P0 + τP1): −(ÃᵀP̃ + P̃Ã) ≻ 0 and P̃ ≻ 0 proved for
/// every such P̃ and every matrix Ã of the box M, the term ÃᵀΔ + ΔÃ bounded entrywise by
/// (|M.mid| + M.rad)ᵀP_rad + P_rad(|M.mid| + M.rad).
/// @throws std::invalid_argument on inconsistent sizes or a negative or non-finite P_rad.
bool VerifiedLyapunovCertificate(const Eigen::Ref<const Eigen::MatrixXd>& P,
                                 const Eigen::Ref<const Eigen::MatrixXd>& P_rad,
                                 const EnclosedMatrix& M);

/// A proved lower bound c > 0 on λ_min(P − AᵀPA) (P symmetric, A square of its size), the
/// rounding of the products accounted for; empty when no c > 0 can be proved.
/// @throws std::invalid_argument on inconsistent sizes or a non-symmetric P.
std::optional<double> VerifiedSteinDecreaseLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& P,
                                                     const Eigen::Ref<const Eigen::MatrixXd>& A);
/// The same bound for every matrix of the box A (enclosure.h): λ_min(P − ÃᵀPÃ) ≥ c for every
/// |Ã − A.mid| ≤ A.rad, the perturbation bounded entrywise by
/// Rᵀ|P||A| + |A|ᵀ|P|R + Rᵀ|P|R (R = A.rad).
std::optional<double> VerifiedSteinDecreaseLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& P,
                                                     const EnclosedMatrix& A);

/// Proves A Schur stable (every |λ| < 1) or not, or says undecided — the discrete-time
/// counterpart (Wimmer, "On the Ostrowski–Schneider inertia theorem", J. Math. Anal. Appl.
/// 1974): if P − AᵀPA ≻ 0 for a symmetric P, A has no eigenvalue on the unit circle and as
/// many outside it as P has negative eigenvalues. P solves AᵀPA − P = −I for the balanced A
/// (SolveDiscreteLyapunov), refined as in VerifyHurwitz; the decisions are reported as
/// HurwitzVerdict's (kStable: ρ(A) < 1 proved; kUnstable: ρ(A) > 1 proved).
/// @throws std::invalid_argument if A is not square or not finite.
HurwitzVerdict VerifySchur(const Eigen::Ref<const Eigen::MatrixXd>& A);
/// The decision for every matrix of the box A at once (enclosure.h): one P with P − ÃᵀPÃ ≻ 0
/// proved for every |Ã − A.mid| ≤ A.rad (docs/theory.md §13), so that
/// kStable proves every matrix of the box Schur and kUnstable proves each of them not Schur.
/// The box is balanced with the midpoint's D (D⁻¹ rad D: exact).
/// @throws std::invalid_argument if A is not square, or its midpoint or radius not finite.
HurwitzVerdict VerifySchur(const EnclosedMatrix& A);

}  // namespace adrcert
