#pragma once
/// @file scaling.h
/// The scaling operator Δm(α) and the error-coordinate scaling S of docs/theory.md §4
/// (eq:general:regulator auxiliary errors), (eq:general:observer auxiliary errors).

#include <Eigen/Core>

namespace adrcert {

/// Δm(α) = diag(α^{m−1} I, …, α I, I) ∈ R^{mn×mn}.
/// @throws std::invalid_argument when m < 1, n < 1 or α is not positive and finite.
Eigen::MatrixXd Delta(int m, double alpha, int n);

/// Diagonal of S = diag(I, (κω)⁻¹I, I, ω⁻¹I, ω⁻²I, I) so that ζ̄ = S ζ with
/// ζ = [e1; e2; z̃1; z̃2; z̃3; ũ] and ζ̄ = [ē; z̄; ũ] (docs/theory.md §4).
Eigen::VectorXd ErrorScalingDiagonal(int n, double omega, double kappa);

}  // namespace adrcert
