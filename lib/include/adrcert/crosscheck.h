#pragma once
/// @file crosscheck.h
/// Predicted vs simulated (`adrcert crosscheck`) and the tuning that minimizes a
/// certified tracking-error bound (`adrcert tune`), MATH.md §8.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "adrcert/certificate_search.h"
#include "adrcert/lyapunov_bounds.h"
#include "adrcert/peak_bound.h"
#include "adrcert/scenario.h"
#include "adrcert/simulation.h"

namespace adrcert {

/// The Lyapunov bounds of the scenario's certificates: for the margin-optimal certificate
/// (MATH.md §7) and for the one tuned to minimize the sound e1 bound.
struct CertifiedBounds {
  BoundInputs inputs;
  OptimizedCertificate certificate;  ///< margin-optimal (status kNotApplicable: no theory).
  LyapunovBounds margin_bounds;      ///< §8 for `certificate` (valid = Λ_V > 0).
  BoundTunedCertificate tuned;       ///< §8 minimized over P.
  /// The best of the two, per quantity (each is a valid bound): empty where none.
  std::optional<double> ultimate_zeta, paper_ultimate_zeta;
  std::optional<Eigen::VectorXd> ultimate_e1;
};
CertifiedBounds ComputeCertifiedBounds(const Scenario& scenario, bool tune_for_bound = true);

struct CrosscheckResult {
  CertifiedBounds lyapunov;
  PeakBound peak;
  SimulationResult simulated;
  std::optional<Eigen::VectorXd> worst_case_e1;  ///< bang-bang input response (if asked).
  /// exp(α · 0.75 t_final), α the exact spectral abscissa: how much of an initial
  /// transient can remain at the start of the simulated tail (the predictions are limsup
  /// bounds; a factor near 1 means the tail is not yet the steady state).
  double transient_factor = 0.0;
  bool sound = false;  ///< every non-null prediction ≥ its simulated value (and the run ok).
};
CrosscheckResult Crosscheck(const Scenario& scenario, bool worst_case);

/// `tune`: minimize the chosen certified e1 bound over (ω, κ) subject to a certificate
/// existing (MATH.md §7), by NLopt Subplex over log ω ∈ [ω0/30, 30ω0], log κ ∈ [0.01, 3]
/// from the best point of a 7×4 grid (ω0 the scenario's ω).
enum class TuneObjective { kTight, kLyapunov };
struct TuneResult {
  bool found = false;
  double omega = 0.0, kappa = 0.0;
  double bound = 0.0;        ///< max over axes of the chosen e1 bound at the optimum.
  double start_bound = 0.0;  ///< the same at the scenario's own (ω, κ) (0 if none).
  int evaluations = 0;
  std::string note;
};
TuneResult Tune(const Scenario& scenario, TuneObjective objective);

}  // namespace adrcert
