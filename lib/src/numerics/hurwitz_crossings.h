#pragma once
// Internal: where an affine matrix family A(μ) = A0 + μA1 can change its Hurwitz status.
// An eigenvalue crosses the imaginary axis only through 0 (det A(μ) = 0) or as a pair with
// λ_i + λ_j = 0 (the bialternate sum 2A(μ)⊙I, whose eigenvalues are the λ_i + λ_j, i < j, is
// singular): a guardian map (Saydy, Tits & Abed, Math. Control Signals Systems 3, 1990). Both
// are affine in μ, so the candidates are the real eigenvalues of two generalized eigenvalue
// problems (QZ). Candidates include real pairs ±a that cross nothing; the caller decides each
// piece between candidates by one stability test. Not installed.

#include <Eigen/Core>
#include <vector>

namespace adrcert::internal {

/// The bialternate sum 2A⊙I: the map X ↦ AX + XAᵀ on antisymmetric X in the basis
/// e_p e_qᵀ − e_q e_pᵀ (p > q), of size N(N − 1)/2.
Eigen::MatrixXd BialternateSum(const Eigen::MatrixXd& A);

/// The real μ in (mu_lo, mu_hi) where A0 + μA1 is singular or has two eigenvalues summing to
/// zero, sorted; each a real generalized eigenvalue (imaginary part ≤ 1e-8 of its modulus).
std::vector<double> HurwitzCrossingCandidates(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1,
                                              double mu_lo, double mu_hi);

}  // namespace adrcert::internal
