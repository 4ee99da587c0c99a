#pragma once
/// @file certificate_weights.h
/// The weights Q̄c, Q̄o of the paper's Lyapunov equations (docs/theory.md §5).

#include <Eigen/Core>

namespace adrcert {

/// Q̄c (2n×2n) and Q̄o (3n×3n), symmetric positive definite.
struct CertificateWeights {
  Eigen::MatrixXd Qc, Qo;
};
/// Q̄c = I, Q̄o = I: the paper's default.
CertificateWeights IdentityWeights(int n);
/// @throws std::invalid_argument naming "certificate.Qc"/"certificate.Qo" if a matrix has
///         the wrong size, is not finite, not symmetric (1e-12 relative) or not SPD.
void ValidateWeights(const CertificateWeights& w, int n);

}  // namespace adrcert
