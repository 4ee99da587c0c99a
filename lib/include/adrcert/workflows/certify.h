#pragma once
/// @file certify.h
/// `adrcert certify`: everything known at the scenario's (ω, κ).

#include <optional>
#include <string>
#include <vector>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/certified_bounds.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/common/outcome.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/analysis/sampled_robust_certificate.h"
#include "adrcert/model/scenario.h"
#include "adrcert/numerics/run_control.h"

namespace adrcert {

/// The sampled loop at the scenario's gains (docs/theory.md §10).
struct SampledCertify {
  SampledLoop loop;
  SampledStability stability;      ///< ρ(A_d) and the proved verdict.
  SamplePeriodLimit period_limit;  ///< the largest period keeping these gains stable.
  SteinCertificate stein;  ///< A_dᵀPA_d − P = −I, verified, with its decay per sample.
  /// The sampled loop at every fixed plant of the scenario's `uncertainty` box
  /// (sampled_robust.h); not_applicable without that field (the default box is the
  /// continuous loop's) or with slopes.
  SampledRobustExact robust_exact;
  /// One V for the sampled loop on the whole box, the plant free to change at every sample
  /// (sampled_robust_certificate.h); not_applicable as robust_exact.
  SampledRobustCertificate robust_certified;
};

/// The robust analyses at the scenario's gains (docs/theory.md §11).
struct RobustCertify {
  RobustBox box;                  ///< RobustBoxOf(scenario).
  bool from_uncertainty = false;  ///< the scenario had an `uncertainty` field.
  RobustExactResult exact;        ///< every fixed point of the box stable; its worst point.
  RobustCertificate certified;    ///< one quadratic V for every vertex, decay maximized.
  /// V = ξᵀ(P0 + P1/T)ξ for a time-invariant lag (not_applicable unless 0 < T_lo < T_hi).
  RobustCertificate parameter_dependent;
};

/// What `certify` decided, claim by claim, in the one vocabulary of outcome.h. Decided in the
/// library (Certify), so that a C++ caller sees what the reports print.
struct CertifyVerdicts {
  Outcome exact;      ///< the nominal loop at (ω, κ) is Hurwitz ("lyapunov_inertia").
  Outcome paper;      ///< the paper's certificate with the scenario's Q̄c, Q̄o holds.
  Outcome optimized;  ///< an optimized block-diagonal certificate holds.
  Outcome sampled;    ///< the sampled loop is Schur ("stein_inertia"); not_applicable when
                      ///< the scenario is not sampled.
  /// The sampled loop is Schur at every fixed plant of the uncertainty box
  /// ("stein_covering"); refuted by a point ("point_unstable").
  Outcome sampled_robust_exact;
  /// One V decreases at every sample for every plant of the box ("common_stein_covering").
  Outcome sampled_robust_certified;
  /// Every fixed point of the box is Hurwitz: proved by the covering ("branch_and_bound"),
  /// by the ωT scaling ("omega_T_scaling") or, where those are undecided, implied by a robust
  /// certificate ("robust_certificate", "parameter_dependent_certificate": a common V
  /// verified at the vertices is one at every fixed point of the multi-affine box, and the
  /// V affine in 1/T is one at each fixed T); refuted only by a point proved unstable
  /// ("corners_and_local_search").
  Outcome robust_exact;
  Outcome robust_certified;            ///< one quadratic V for the whole box holds.
  Outcome robust_parameter_dependent;  ///< the V affine in 1/T holds (constant lag).
};

struct CertifyOptions {
  /// Budget, progress (stages done of the total) and cancel. The budget is checked between
  /// the stages — the nominal loop and the paper's certificate (always computed), the
  /// optimized certificate with its bounds, the sampled loop, the robust exact verdict, the
  /// robust certificate, the constant-T certificate — so a stage in progress runs to its end.
  RunControl control;
  /// Empty when valid, else a message naming the field.
  [[nodiscard]] std::string Validate() const;
};

/// Everything `certify` reports at the scenario's (ω, κ).
struct CertifySummary {
  ExactStability exact;
  TimeConstantLimit T_limit;       ///< largest uniformly scaled T keeping the gains stable.
  PaperCertificate paper;          ///< with the scenario's Q̄c, Q̄o; certificates assume w_c on.
  OptimizedCertificate optimized;  ///< the optimized block-diagonal certificate (docs/theory.md §7).
  CertifiedBounds bounds;          ///< docs/theory.md §8 for `optimized` (and a bound-tuned one).
  std::vector<std::string> warnings;      ///< NumericalWarnings of the plant and gains.
  std::optional<SampledCertify> sampled;  ///< when simulation.mode is "sampled".
  RobustCertify robust;                   ///< always (the default box without `uncertainty`).
  CertifyVerdicts verdicts;               ///< what the above decides, claim by claim.
  /// kTimeLimit and the stages left out ("optimized_certificate", "bounds", "sampled",
  /// "robust.exact", "robust.certified", "robust.parameter_dependent",
  /// "sampled.robust.exact", "sampled.robust.certified") when the budget ran
  /// out; their verdicts are undecided with termination kTimeLimit.
  Completion completion;
};

/// The certificate is searched once and passed on to the bounds.
/// @throws std::invalid_argument when the scenario or the options are invalid.
CertifySummary Certify(const Scenario& scenario, const CertifyOptions& options = {});

using CertifyResult [[deprecated("renamed CertifySummary")]] = CertifySummary;

}  // namespace adrcert
