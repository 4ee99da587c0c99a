#pragma once
/// @file lyapunov_bounds.h
/// The perturbation bounds Λ_V, Γ_V of docs/theory.md §8 (the re-derivation of the paper's
/// (eq:general:stability:Lyapunov negative definiteness), (eq:general:stability:Lyapunov
/// perturbation)) and the ultimate bounds on ‖ζ̄‖ and |e1| that follow, for a certificate
/// P = diag(P̄c, P̄o, γI).

#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>

#include "adrcert/analysis/bound_inputs.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"

namespace adrcert {

/// The signal derivatives as exact linear maps of the unscaled ζ = [e1 e2 z̃1 z̃2 z̃3 ũ]
/// (docs/theory.md §8): x1' = xd' + Lx1 ζ, x2' = xd'' + Lx2 ζ, ẑ1' = xd' + Lz1 ζ,
/// ẑ2' = xd'' + Lz2 ζ, u' = Lu ζ (each n × 6n).
struct SignalDerivativeMaps {
  Eigen::MatrixXd x1, x2, z1, z2, u;
};
SignalDerivativeMaps DerivativeMaps(const Plant& plant, const PhysicalGains& gains);

/// Λ_V, Γ_V and the ultimate bounds for one certificate.
struct LyapunovBounds {
  /// The λ_min(Q_Y1) the bound uses: a proved lower bound (kVerified) or the estimate.
  double lambda_min_QY1 = 0.0;
  double lambda_min_QY1_estimate = 0.0;  ///< the double-precision eigenvalue.
  double Lambda_V = 0.0;                 ///< ½ω λ_min(Q_Y1) − a.
  double Gamma_V = 0.0;                  ///< b.
  bool valid = false;                    ///< Λ_V > 0 (else no bound).
  double paper_ultimate_zeta = 0.0;      ///< Γ_V/Λ_V, the paper's (eq:control:conclusion).
  double ultimate_zeta = 0.0;            ///< √(λmax(P)/λmin(P))·Γ_V/Λ_V (sound).
  Eigen::VectorXd ultimate_e1;           ///< r√λmax(P)·√((P⁻¹)_ii), per axis.
  double a = 0.0, b = 0.0;               ///< the two coefficients of docs/theory.md §8.
};

/// How the eigenvalues behind a bound are obtained.
enum class BoundRigor {
  kVerified,  ///< λ_min(Q_Y1), λ_min(P) proved from below, λ_max(P) from above, with the
              ///< rounding of their computation (numerics/verified.h); invalid (no bound)
              ///< where no positive λ_min(Q_Y1) can be proved. Every reported bound.
  kEstimate,  ///< double-precision eigenvalues: only inside searches, never reported.
};

/// For P = diag(P̄c, P̄o, γI) at the gains' (ω, κ). γ = 1 is the paper's V.
/// @throws std::invalid_argument on size mismatch.
LyapunovBounds ComputeLyapunovBounds(const Plant& plant, const ScaledGains& gains,
                                     const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& Po,
                                     double gamma, const BoundInputs& inputs,
                                     BoundRigor rigor = BoundRigor::kVerified);

/// A certificate chosen to minimize the sound e1 bound (max over axes) instead of
/// maximizing the margin: NLopt Subplex over Cholesky factors of P̄c, P̄o (γ = 1; the
/// bound is invariant to scaling P) from a starting certificate, at most 400 evaluations per
/// unknown and 45 600 in all (those of 4 axes). `stop` (may be empty) is polled before each
/// evaluation: once true the search keeps the best point found, verified as ever.
struct BoundTunedCertificate {
  bool found = false;  ///< a P with Λ_V > 0 and a verified Q_Y1 ≻ 0.
  Eigen::MatrixXd Pc, Po;
  LyapunovBounds bounds;
  int evaluations = 0;
  std::string note;
};
BoundTunedCertificate TuneCertificateForBound(const Plant& plant, const ScaledGains& gains,
                                              const Eigen::MatrixXd& Pc0,
                                              const Eigen::MatrixXd& Po0, const BoundInputs& inputs,
                                              const std::function<bool()>& stop = {});

}  // namespace adrcert
