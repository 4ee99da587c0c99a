#pragma once
/// @file certificate_search.h
/// The optimized block-diagonal certificate of MATH.md §7: search
/// V = ½ ζ̄ᵀ diag(P̄c, P̄o, γI) ζ̄ over all P̄c, P̄o, γ (the Proposition's "if there exist
/// Q_o, Q_c"), so that Q(P) = −(P A_s + A_sᵀ P)/ω ≻ 0.
///
/// Q(P) is affine in P, so λ_min(Q(P)) is concave and the search is a convex problem: a
/// local optimum is global. The search runs in balanced coordinates (a diagonal congruence
/// that keeps the block structure, P = F⁻¹P̂F⁻¹, Q = F⁻¹Q̂F⁻¹), with tr P̂ = 1 eliminated,
/// and maximizes the smooth concave soft-min −(1/t) log Σ exp(−t λ_i) ≤ λ_min by NLopt's
/// L-BFGS with the exact gradient (eigenvector outer products), sharpening t in stages.
/// The decay margin μ = λ_min(Q, P) (V' ≤ −ωμV) is then maximized by Dinkelbach's
/// iteration for this generalized eigenvalue problem: c ← μ(P), P ← argmax λ_min(Q(P) − cP).
/// Every answer is re-verified: P is rescaled to γ = 1 (the paper's V), Q_Y1 is recomputed
/// from the block formula of (eq:general:stability:Y1) with the printed P̄c, P̄o and tested by
/// Cholesky with margin, and on the independent construction −(P A_s + A_sᵀ P)/ω.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "adrcert/gains.h"
#include "adrcert/interval_search.h"
#include "adrcert/plant.h"
#include "adrcert/positive_definite.h"

namespace adrcert {

struct CertificateSearchOptions {
  /// NLopt evaluations allowed per concave solve (one sharpness stage).
  int max_evaluations_per_stage = 400;
  /// Dinkelbach iterations for the decay margin (0: stop at the first certificate found).
  int max_margin_iterations = 12;
  /// Dinkelbach stops when the margin improves by less than this, relative.
  double margin_tolerance = 1e-5;
  /// Empty when valid, else a message naming the field, its value and the constraint.
  [[nodiscard]] std::string Validate() const;
};

/// The optimized certificate at one (ω, κ).
struct OptimizedCertificate {
  enum class Status {
    kCertified,           ///< Q_Y1 ≻ 0 (Cholesky with margin) for the reported P̄c, P̄o,
                          ///< confirmed on the independent construction.
    kNotFound,            ///< the search's best point has λ_min(Q(P)) ≤ 0: no certificate
                          ///< found (the convex optimum is ≤ 0 up to solver accuracy).
    kVerificationFailed,  ///< the search claimed a certificate that the recomputation
                          ///< rejected (reported, never certified).
    kNotApplicable        ///< B0 ≠ B (or w_c off): the certificate theory does not apply.
  };
  Status status = Status::kNotApplicable;
  bool certified = false;
  Eigen::MatrixXd Pc, Po;   ///< scaled so that the ũ weight γ = 1 (the paper's V).
  Eigen::MatrixXd QY1;      ///< Q_Y1 recomputed from Pc, Po by the block formula.
  double lambda_min = 0.0;  ///< λ_min(Q_Y1) for the reported Pc, Po.
  double margin = 0.0;      ///< μ = λ_min(Q_Y1, diag(P̄c, P̄o, I)); V' ≤ −ωμV.
  /// The search objective at its best point: max λ_min(Q̂(P̂)) over tr P̂ = 1 in the
  /// balanced coordinates, divided by ‖Q̂‖₂; positive iff a certificate was found.
  double normalized_lambda_min = 0.0;
  PositiveDefiniteCheck check;    ///< the Cholesky decision on QY1.
  std::optional<double> T_scale;  ///< valid for all T' = s·T, s ≤ T_scale (MATH.md §6).
  Eigen::VectorXd T_cert;         ///< T_scale · T.
  int evaluations = 0;            ///< objective evaluations used.
  std::string solver_note;        ///< how NLopt stopped in the last solve (for reports).
};

/// Warm-startable searcher for one plant and fixed κ, K̄ (the scans' inner loop).
class CertificateSearcher {
 public:
  /// @throws std::invalid_argument when the options are invalid or sizes mismatch.
  CertificateSearcher(const Plant& plant, const ScaledGains& gains,
                      const CertificateSearchOptions& options = {});
  ~CertificateSearcher();
  CertificateSearcher(const CertificateSearcher&) = delete;
  CertificateSearcher& operator=(const CertificateSearcher&) = delete;

  /// Whether a block-diagonal certificate exists at ω (phase one only: stops at the first
  /// verified certificate). Warm-starts from the last point found.
  bool Exists(double omega);
  /// The certificate at ω with the decay margin maximized.
  OptimizedCertificate Optimize(double omega);

 private:
  struct Impl;
  Impl* impl_;
};

/// One-shot: the optimized certificate at gains.omega.
OptimizedCertificate SearchCertificate(const Plant& plant, const ScaledGains& gains,
                                       const CertificateSearchOptions& options = {});

/// The ω where a block-diagonal certificate exists, for fixed κ, K̄ (gains.omega ignored).
/// Only ω inside `exact` (the exact stable set, a superset) are searched, with the scan
/// density of `scan` and bisection to its tolerance. An interval that reaches the start of
/// a stable interval that itself starts at 0 is reported from 0: as ωT → 0 the
/// (e, z̃) part of A_s is block triangular with Hurwitz diagonal blocks, which a
/// block-diagonal P always certifies (MATH.md §3 time scaling). Empty when B0 ≠ B.
IntervalSet OptimizedCertificateOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                               const IntervalSet& exact, const LogScanOptions& scan,
                                               const CertificateSearchOptions& options = {});

}  // namespace adrcert
