#pragma once
/// @file certificate.h
/// The block-diagonal Lyapunov certificate of docs/theory.md §5–§7, coded once:
/// P = diag(P̄c, P̄o, γI) in the scaled coordinates ζ̄, its decrease matrix
/// Q(P) = −(P A_s + A_sᵀ P)/ω, and the independent re-verification every reported
/// certificate passes.

#include <Eigen/Core>
#include <string_view>

#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert {

/// P = diag(P̄c, P̄o, γ I) ∈ R^{6n×6n} (Pc 2n×2n, Po 3n×3n); γ = 1 is the paper's V
/// (docs/theory.md §5).
Eigen::MatrixXd CompositeP(const Eigen::Ref<const Eigen::MatrixXd>& Pc,
                           const Eigen::Ref<const Eigen::MatrixXd>& Po, double gamma = 1.0);

/// Q(P) = −(P A_s + A_sᵀ P)/ω: for V = ½ζ̄ᵀPζ̄ and ζ̄' = A_s ζ̄, V' = −½ω ζ̄ᵀQζ̄. With
/// P = CompositeP(P̄c, P̄o, 1) it equals Q_Y1 of (eq:general:stability:Y1) (the identity of
/// docs/theory.md §6). Affine in P; any matrix similar to A_s by a diagonal congruence may be used.
Eigen::MatrixXd LyapunovDecreaseMatrix(const Eigen::Ref<const Eigen::MatrixXd>& P,
                                       const Eigen::Ref<const Eigen::MatrixXd>& As, double omega);

/// The re-verification of a candidate certificate P̄c, P̄o (γ = 1) at gains.omega.
struct CertificateVerification {
  enum class Status {
    kCertified,                  ///< Q_Y1 (block formula) and −(PA_s + A_sᵀP)/ω both pass
                                 ///< Cholesky with the margin, and P̄c, P̄o ≻ 0 (Cholesky).
    kNotPositiveDefinite,        ///< both constructions of Q_Y1 fail the margin test.
    kConstructionsDisagree,      ///< one construction passes, the other fails.
    kBlocksNotPositiveDefinite,  ///< Q_Y1 passes but P̄c or P̄o is not positive definite.
  };
  Status status = Status::kNotPositiveDefinite;
  Eigen::MatrixXd QY1;                         ///< block formula (eq:general:stability:Y1).
  PositiveDefiniteCheck check;                 ///< the Cholesky decision on QY1.
  bool independent_positive_definite = false;  ///< on −(PA_s + A_sᵀP)/ω.
  double identity_mismatch = 0.0;  ///< ‖Q_Y1(block) − Q_Y1(independent)‖_F/‖Q_Y1‖_F.
  [[nodiscard]] bool certified() const { return status == Status::kCertified; }
};
std::string_view ToString(CertificateVerification::Status s);

/// Recomputes Q_Y1 for P̄c, P̄o from the block formula and from A_s, decides both by
/// CheckPositiveDefinite (margin kDefaultPositiveDefiniteMargin) and P̄c, P̄o by Cholesky.
/// `scaled_lambda_min` also fills check.scaled_lambda_min.
/// @throws std::invalid_argument on size mismatch.
CertificateVerification VerifyCertificate(const Plant& plant, const ScaledGains& gains,
                                          const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& Po,
                                          bool scaled_lambda_min = false);

}  // namespace adrcert
