#pragma once
/// @file scenario.h
/// A scenario: plant, gains, certificate weights, compensation, disturbance, derivative
/// bounds, trajectory and simulation settings — everything one run of the tool is about.
/// Reading it from the JSON format of docs/json.md is io/scenario_json.h. Every field
/// not given takes the default documented on it. The analyses and the simulator never see
/// a Scenario (workflows/ take it apart).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "adrcert/model/certificate_weights.h"
#include "adrcert/model/compensation.h"
#include "adrcert/model/derivative_bounds.h"
#include "adrcert/model/disturbance.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/plant.h"
#include "adrcert/model/trajectory.h"
#include "adrcert/model/uncertainty.h"
#include "adrcert/model/simulation_settings.h"

namespace adrcert {

/// How the gains were given in the file.
enum class GainsForm { kScaled, kPhysical };
/// "scaled" / "physical".
const char* ToString(GainsForm form);

struct Scenario {
  std::string source = "<built-in default>";  ///< file name, for messages and reports.
  Plant plant;
  GainsForm gains_form = GainsForm::kScaled;
  /// The gains, held in one form: scaled (ω, κ, K̄). Physical gains in a file are stored
  /// through ToScaled with the file's "omega"/"kappa" or DefaultScaling; `physical()`
  /// computes the other form, so the two can never disagree.
  ScaledGains gains;
  CertificateWeights weights;
  Compensation compensation;
  Disturbance disturbance;
  DerivativeBounds bounds;
  bool bounds_given = false;  ///< the file had a "bounds" object (else derived from models).
  Trajectory trajectory;      ///< default: sine, amplitude 1, omega 10 (the paper's xd).
  SimulationSettings simulation;
  /// The `uncertainty` field (docs/theory.md §11); absent: the robust analyses cover B as given and
  /// every lag in [0, T] (the paper's T-monotone claim).
  std::optional<Uncertainty> uncertainty;

  [[nodiscard]] int n() const { return plant.n(); }
  /// Kp, Kd, K1..K3 (eq:design:scaled_gains).
  [[nodiscard]] PhysicalGains physical() const { return ToPhysical(gains); }
};

/// The paper's simulation plant (docs/theory.md §9): n = 1, B = 1, T = 0.1 s, K̄o = (3, 3, 1),
/// K̄c = (1, 2), κ = 0.01, ω = 1, w_c on, xd = sin(10 t).
Scenario DefaultScenario();

/// A scenario for `plant` with every other field at its default (identity weights, the
/// default trajectory per axis, zero initial state); `gains` must still be set.
Scenario ScenarioWithDefaults(const Plant& plant);

}  // namespace adrcert
