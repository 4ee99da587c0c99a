#pragma once
/// @file certificate_search.h
/// The optimized block-diagonal certificate of docs/theory.md §7: search
/// V = ½ ζ̄ᵀ diag(P̄c, P̄o, γI) ζ̄ over all P̄c, P̄o, γ (the Proposition's "if there exist
/// Q_o, Q_c"), so that Q(P) = −(P A_s + A_sᵀ P)/ω ≻ 0.
///
/// Q(P) is affine in P, so the search is a convex problem. What is maximized is the decay
/// margin μ(P) = λ_min(Q(P), P) (V' ≤ −ωμV in the unperturbed case): scale-free (invariant
/// under P → sP and under the block-diagonal congruences that relate different scalings),
/// quasi-concave, and positive iff a certificate exists. It is solved as a generalized
/// eigenvalue problem by the method of centers (Boyd, El Ghaoui, Feron & Balakrishnan,
/// "Linear Matrix Inequalities in System and Control Theory", SIAM 1994, §2.4) with
/// damped-Newton analytic centers of log det(Q − cP) + log det P; existence alone (ω scans)
/// by a phase-one SDP (maximize s with Q − sR ⪰ 0, P ⪰ 0) on the library's SDP layer (its
/// barrier method), decided by the path's duality-gap bound. Both run
/// in diagonally rescaled coordinates that keep the block structure. A cold start is found
/// with NLopt (Subplex over the two block weights of the paper's Q̄ = I certificate, so the
/// start is never worse than the paper's). Every answer is re-verified: P is rescaled to
/// γ = 1 (the paper's V), Q_Y1 is recomputed from the block formula of
/// (eq:general:stability:Y1) with the reported P̄c, P̄o and tested by Cholesky with margin,
/// and on the independent construction −(P A_s + A_sᵀ P)/ω.

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/common/outcome.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/positive_definite.h"

namespace adrcert {

struct CertificateSearchOptions {
  /// Outer iterations of the method of centers (margin search).
  int max_center_iterations = 400;
  /// Newton steps allowed to the phase-one solver of the existence test.
  int max_newton_steps = 400;
  /// The method of centers stops when μ(P_center) − c ≤ tol·|μ|.
  double margin_tolerance = 1e-5;
  /// OptimizedCertificateOmegaIntervals: solve alike or decoupled axes as one-axis SDPs
  /// (OptimizedCertifiedEdge's reduce_axes), and CertificateSearcher::Exists: test coupled
  /// modal axes beyond 4 per distinct lag; false keeps the full SDP and the whole phase one (a
  /// test oracle).
  bool reduce_axes = true;
  /// The workflow's budget (StageRunner; may be empty), polled before each Newton step of
  /// every search. Once it returns true: Optimize's method of centers stops and reports the
  /// best point it has, verified as ever (a certificate's margin stays a proved lower bound),
  /// with solver_note "stopped at the time limit"; Exists answers kUndecided; the optimized
  /// ω set (OptimizedCertificateOmegaIntervals) keeps only what it verified before (empty,
  /// `undecided` = 1, when the edge's SDP was cut).
  std::function<bool()> stop;
  /// Empty when valid, else a message naming the field, its value and the constraint.
  [[nodiscard]] std::string Validate() const;
};

/// The optimized certificate at one (ω, κ).
struct OptimizedCertificate {
  enum class Status {
    kCertified,           ///< Q_Y1 ≻ 0 (Cholesky with margin) for the reported P̄c, P̄o,
                          ///< confirmed on the independent construction.
    kNotFound,            ///< the best margin found is ≤ 0: no certificate found (the
                          ///< optimum is ≤ 0 up to solver accuracy).
    kVerificationFailed,  ///< the search claimed a certificate that the recomputation
                          ///< rejected (reported, never certified).
    kNotApplicable        ///< B0 ≠ B (or w_c off): the certificate theory does not apply.
  };
  Status status = Status::kNotApplicable;
  [[nodiscard]] bool certified() const { return status == Status::kCertified; }
  Eigen::MatrixXd Pc, Po;   ///< scaled so that the ũ weight γ = 1 (the paper's V).
  Eigen::MatrixXd QY1;      ///< Q_Y1 recomputed from Pc, Po by the block formula.
  double lambda_min = 0.0;  ///< λ_min(Q_Y1) for the reported Pc, Po.
  /// μ = λ_min(Q_Y1, diag(P̄c, P̄o, I)); V' ≤ −ωμV. Also set when not certified: the best
  /// (non-positive) margin found.
  double margin = 0.0;
  PositiveDefiniteCheck check;    ///< the Cholesky decision on QY1.
  std::optional<double> T_scale;  ///< valid for all T' = s·T, s ≤ T_scale (docs/theory.md §6).
  Eigen::VectorXd T_cert;         ///< T_scale · T.
  int evaluations = 0;            ///< Newton steps used.
  std::string solver_note;        ///< how the search stopped (for reports).
};
/// "certified", "not_found", "verification_failed", "not_applicable".
std::string_view ToString(OptimizedCertificate::Status s);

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
  /// verified certificate). Warm-starts from the last point found. Beyond 4 coupled axes that
  /// split in modal coordinates (B_model = B, one K̄): phase one per distinct lag on its
  /// one-axis loop (one refuted refutes the loop; all proved, their certificates lifted to
  /// the loop and verified; otherwise the whole phase one answers).
  /// - kProved: a P̄c, P̄o was found and passed VerifyCertificate (certificate.h);
  /// - kRefuted: phase one proved max μ < 0 up to its accuracy (at a central point of the
  ///   path the duality-gap bound s + gap < 0, or the gap at 1e-9 of its scale without a
  ///   verified certificate: max μ within round-off of 0 or below), or B0 ≠ B;
  /// - kUndecided: neither within the Newton-step budget (max_newton_steps), or the path
  ///   ended unconverged: reported as "not certified", never as "no".
  Verdict Exists(double omega);
  /// The certificate at ω with the decay margin maximized. Beyond 4 coupled axes that split
  /// in modal coordinates (B_model = B, one K̄; docs/theory.md §7): the worst axis's one-axis
  /// certificate lifted to the loop and verified (solver_note says so).
  OptimizedCertificate Optimize(double omega);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-shot: the optimized certificate at gains.omega.
OptimizedCertificate SearchCertificate(const Plant& plant, const ScaledGains& gains,
                                       const CertificateSearchOptions& options = {});

/// The ω where a block-diagonal certificate exists, for fixed κ, K̄ (gains.omega ignored):
/// the interval (0, ω_c] of OptimizedCertifiedEdge (one SDP; its end verified), open at
/// scan.hi when ω_c reaches it, empty when ω_c < scan.lo or none exists. A converged SDP's
/// end is the edge (to its gap bound); a non-converged one is only a lower bracket: there the
/// existence test at ω_c(1 + 1e-7) decides, and where it finds a certificate the end moves up
/// by growing steps while it certifies and is bisected to max(scan.relative_tolerance, 1e-9)
/// — the set is an interval (`evaluations` counts the SDP and these tests). Where the SDP is
/// undecided the set is that of OptimizedCertificateOmegaIntervalsByBisection. `exact` (the exact
/// stable set) only sets the SDP's scaling; the certified set lies inside it by Lyapunov's theorem.
/// Empty when B0 ≠ B.
IntervalSet OptimizedCertificateOmegaIntervals(const Plant& plant, const ScaledGains& gains,
                                               const IntervalSet& exact, const LogScanOptions& scan,
                                               const CertificateSearchOptions& options = {});

/// The same set by the earlier method, kept as the test oracle of the one-SDP edge: a scan
/// with the existence test (CertificateSearcher::Exists) inside `exact`, bisected to
/// scan.relative_tolerance. An undecided point counts as not certified (the set stays
/// sound) and is counted in `undecided`. An interval that reaches the start of a stable
/// interval that itself starts at 0 is reported from 0: as ωT → 0 the (e, z̃) part of A_s is
/// block triangular with Hurwitz diagonal blocks, which a block-diagonal P always
/// certifies (docs/theory.md §3 time scaling).
IntervalSet OptimizedCertificateOmegaIntervalsByBisection(
    const Plant& plant, const ScaledGains& gains, const IntervalSet& exact,
    const LogScanOptions& scan, const CertificateSearchOptions& options = {});

}  // namespace adrcert
