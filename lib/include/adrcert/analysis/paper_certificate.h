#pragma once
/// @file paper_certificate.h
/// The paper's Lyapunov certificate: V = ½ēᵀP̄cē + ½z̄ᵀP̄oz̄ + ½ũᵀũ with P̄c, P̄o from the
/// Lyapunov equations for chosen Q̄c, Q̄o, and the composite matrix Q_Y1 of
/// (eq:general:stability:Y1), docs/theory.md §5–§6. Condition C1 is Q_Y1 ≻ 0.
/// Assumes B0 = B (the theory of docs/theory.md §4–§7).

#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "adrcert/model/certificate_weights.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert {

/// P̄c, P̄o solving H̄cᵀP̄c + P̄cH̄c = −Q̄c, H̄oᵀP̄o + P̄oH̄o = −Q̄o (eq:general:Lyapunov
/// equation, corrected form, docs/theory.md §5). Independent of ω and κ.
struct ScaledLyapunovPair {
  Eigen::MatrixXd Pc, Po;
  double residual_c = 0.0, residual_o = 0.0;  ///< relative residuals of the two solves.
};
ScaledLyapunovPair SolveScaledLyapunov(const ScaledGains& gains, const CertificateWeights& w);

/// Q_Y1 from its block formula (eq:general:stability:Y1), docs/theory.md §6, for any symmetric
/// P̄c, P̄o (Q̄ := −(H̄ᵀP̄ + P̄H̄)). gains.omega, gains.kappa are the point evaluated.
Eigen::MatrixXd QY1Matrix(const Plant& plant, const ScaledGains& gains, const Eigen::MatrixXd& Pc,
                          const Eigen::MatrixXd& Po);

/// The independent construction Q_Y1 = −(P A_s + A_sᵀ P)/ω with P = diag(P̄c, P̄o, I) and
/// A_s from ScaledErrorDynamicsMatrix (the identity of docs/theory.md §6).
Eigen::MatrixXd QY1FromScaledDynamics(const Plant& plant, const ScaledGains& gains,
                                      const Eigen::MatrixXd& Pc, const Eigen::MatrixXd& Po);

/// Q_Y1 as a function of ω for fixed κ, K̄, B, T, P̄c, P̄o:
///   Q_Y1(ω) = Q0 + ω⁻² Ma + ω² Mb + ω⁻¹ Mt,
/// the blocks of (eq:general:stability:Y1) grouped by their power of ω. Built once, each
/// evaluation is three scaled additions; used by the ω scans.
class QY1Family {
 public:
  QY1Family(const Plant& plant, const ScaledGains& gains, const Eigen::MatrixXd& Pc,
            const Eigen::MatrixXd& Po);
  /// Q_Y1 at ω (> 0), written into out (resized as needed).
  void Evaluate(double omega, Eigen::MatrixXd& out) const;
  [[nodiscard]] Eigen::MatrixXd Evaluate(double omega) const;

 private:
  Eigen::MatrixXd q0_, ma_, mb_, mt_;
};

/// The paper's certificate at one (ω, κ).
struct PaperCertificate {
  enum class Status {
    kCertified,            ///< Q_Y1 ≻ 0 by Cholesky with margin, confirmed on the
                           ///< independent construction.
    kNotPositiveDefinite,  ///< Q_Y1 is not positive definite (with the margin).
    kVerificationFailed,   ///< the two constructions of Q_Y1 disagreed on definiteness.
    kNotApplicable         ///< B0 ≠ B or w_c off: the certificate theory does not cover it.
  };
  Status status = Status::kNotApplicable;
  [[nodiscard]] bool certified() const { return status == Status::kCertified; }
  ScaledLyapunovPair lyapunov;  ///< P̄c, P̄o and residuals.
  Eigen::MatrixXd Qc, Qo;       ///< the weights used.
  Eigen::MatrixXd QY1;          ///< Q_Y1 (block formula).
  double lambda_min = 0.0;      ///< λ_min(Q_Y1).
  /// μ = λ_min(Q_Y1, P), P = diag(P̄c, P̄o, I): in the unperturbed case V' ≤ −ω μ V.
  double decay_margin = 0.0;
  PositiveDefiniteCheck check;     ///< the Cholesky decision.
  double identity_mismatch = 0.0;  ///< ‖Q_Y1(block) − Q_Y1(−(PA_s + A_sᵀP)/ω)‖/‖Q_Y1‖.
  /// The certificate stays valid for every T' = s·T with s ≤ T_scale (docs/theory.md §6, T enters
  /// only as 2ω⁻¹T⁻¹); empty when no s > 0 certifies. Closed form by a Schur complement.
  std::optional<double> T_scale;
  Eigen::VectorXd T_cert;  ///< T_scale · T (when T_scale is set).
};

/// The report names: "certified", "not_positive_definite", "verification_failed",
/// "not_applicable".
std::string_view ToString(PaperCertificate::Status s);

PaperCertificate EvaluatePaperCertificate(const Plant& plant, const ScaledGains& gains,
                                          const CertificateWeights& weights);

/// Largest s with Q_Y1(T' = s·T) ≻ 0 (margin-free Schur-complement formula), or empty.
std::optional<double> CertifiedTimeConstantScale(const Eigen::MatrixXd& QY1, const Plant& plant,
                                                 double omega);

/// The ω where Q_Y1 ≻ 0 (Cholesky with margin) for fixed κ, K̄ and weights (gains.omega
/// ignored); empty when B0 ≠ B.
IntervalSet PaperCertificateOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                           const CertificateWeights& weights,
                                           const LogScanOptions& options);

}  // namespace adrcert
