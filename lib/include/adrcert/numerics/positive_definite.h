#pragma once
/// @file positive_definite.h
/// Positive definiteness decided by Cholesky with a stated, scale-free margin.

#include <Eigen/Core>
#include <optional>

namespace adrcert {

/// Default relative margin δ of CheckPositiveDefinite. It exceeds the backward error of the
/// Cholesky factorization (≈ 6n·ε for the 6n×6n matrices of this library, n ≤ 10) by
/// four orders of magnitude, so a matrix accepted here is positive definite also after
/// round-off in its assembly.
inline constexpr double kDefaultPositiveDefiniteMargin = 1e-10;

struct PositiveDefiniteCheck {
  bool positive_definite = false;  ///< D Q D − δ I admits a Cholesky factorization.
  double margin = 0.0;             ///< δ used.
  /// Smallest eigenvalue of the Jacobi-scaled matrix D Q D, D = diag(Q)^{-1/2}; only
  /// computed when requested (NaN-free: 0 when some diagonal entry is ≤ 0).
  double scaled_lambda_min = 0.0;
};

/// Q ≻ 0 decided as: every diagonal entry > 0 and D Q D − δ I = L Lᵀ (Cholesky), with
/// D = diag(Q)^{-1/2}. Congruence by D preserves definiteness, so the test is invariant
/// to the badly balanced scales of Q_Y1 (entries from ω⁻² to ω²) and δ is relative to the
/// unit diagonal. Q is symmetrized as (Q + Qᵀ)/2 first.
/// @throws std::invalid_argument if Q is not square or δ is not in [0, 1).
PositiveDefiniteCheck CheckPositiveDefinite(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                            double relative_margin = kDefaultPositiveDefiniteMargin,
                                            bool compute_scaled_lambda_min = false);

/// CheckPositiveDefinite(Q, δ).positive_definite with Q's own storage as the work buffer: Q
/// is overwritten (its lower triangle with the Cholesky factor), nothing is allocated. The
/// same decision from the same arithmetic on the lower triangle (which is all the Cholesky
/// reads); for scans that rebuild Q at every point.
/// @throws std::invalid_argument as CheckPositiveDefinite.
bool PositiveDefiniteInPlace(Eigen::Ref<Eigen::MatrixXd> Q,
                             double relative_margin = kDefaultPositiveDefiniteMargin);

/// Smallest eigenvalue of a symmetric matrix (self-adjoint QR iteration).
double SymmetricLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q);

/// Smallest generalized eigenvalue μ of Q x = μ P x for symmetric Q and P ≻ 0
/// (by Cholesky of P: μ = λ_min(L⁻¹ Q L⁻ᵀ)), a double-precision estimate; empty when the
/// Cholesky factorization of P fails (P not positive definite at working precision: a
/// numerical outcome, not a bad argument). VerifiedGeneralizedLambdaMin (verified.h) gives
/// a proved lower bound.
/// @throws std::invalid_argument if the sizes differ.
std::optional<double> GeneralizedLambdaMin(const Eigen::Ref<const Eigen::MatrixXd>& Q,
                                           const Eigen::Ref<const Eigen::MatrixXd>& P);

}  // namespace adrcert
