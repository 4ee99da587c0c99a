#pragma once
// Internal: where an affine matrix family A(μ) = A0 + μA1 can change its Hurwitz status.
// An eigenvalue crosses the imaginary axis only through 0 (det A(μ) = 0) or as a pair with
// λ_i + λ_j = 0 (the bialternate sum 2A(μ)⊙I, whose eigenvalues are the λ_i + λ_j, i < j, is
// singular): a guardian map (Saydy, Tits & Abed, Math. Control Signals Systems 3, 1990). Both
// are affine in μ, so the candidates are the real eigenvalues of two generalized eigenvalue
// problems (QZ). Candidates include real pairs ±a that cross nothing; the caller decides each
// piece between candidates by one stability test. Not installed.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace adrcert::internal {

/// The bialternate sum 2A⊙I: the map X ↦ AX + XAᵀ on antisymmetric X in the basis
/// e_p e_qᵀ − e_q e_pᵀ (p > q), of size N(N − 1)/2.
Eigen::MatrixXd BialternateSum(const Eigen::MatrixXd& A);

/// The real μ in (mu_lo, mu_hi) where A0 + μA1 is singular or has two eigenvalues summing to
/// zero, sorted; each a real generalized eigenvalue (imaginary part ≤ 1e-8 of its modulus).
/// std::nullopt when a QZ iteration did not converge (or a pencil is not finite): then the
/// candidates are not known to be complete.
std::optional<std::vector<double>> HurwitzCrossingCandidates(const Eigen::MatrixXd& A0,
                                                             const Eigen::MatrixXd& A1,
                                                             double mu_lo, double mu_hi);

/// Whether A is Hurwitz by the Routh–Hurwitz criterion on its characteristic polynomial (from
/// the Hessenberg form of the balanced A, by La Budde's recurrence: O(N³) with no QR
/// iteration, ~3× cheaper than an eigenvalue solve at N = 6): a cheap consistency test, not a
/// proof. std::nullopt where the Routh array meets a first-column entry within 1e-9 of its
/// row's scale (an eigenvalue near the imaginary axis, or a polynomial too ill-conditioned to
/// say): the caller then asks the eigenvalues.
std::optional<bool> RouthHurwitzStable(const Eigen::MatrixXd& A);

}  // namespace adrcert::internal
