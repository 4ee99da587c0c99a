#pragma once
/// @file spectral.h
/// Eigenvalues and spectral abscissa of a real square matrix, after diagonal balancing.

#include <Eigen/Core>

namespace adrcert {

/// D⁻¹ A D with D diagonal (powers of 2) chosen so that rows and columns have comparable
/// norms (Parlett & Reinsch 1969; LAPACK DGEBAL without permutation). Similar to A, so the
/// eigenvalues are unchanged, but their computed values are far more accurate for the
/// closed-loop matrices here whose entries range from 1/T to ω³.
Eigen::MatrixXd Balance(const Eigen::Ref<const Eigen::MatrixXd>& A);
/// The same, also returning the diagonal of D (powers of 2: D⁻¹AD is exact).
Eigen::MatrixXd Balance(const Eigen::Ref<const Eigen::MatrixXd>& A, Eigen::VectorXd* d);

/// All eigenvalues of A (balanced, then Eigen's real Schur QR).
/// @throws std::invalid_argument if A is not square or not finite.
Eigen::VectorXcd Eigenvalues(const Eigen::Ref<const Eigen::MatrixXd>& A);

/// α(A) = max Re λ(A) (docs/theory.md §3).
/// @throws std::invalid_argument if A is not square, empty or not finite.
double SpectralAbscissa(const Eigen::Ref<const Eigen::MatrixXd>& A);

}  // namespace adrcert
