#pragma once
/// @file scenario.h
/// A scenario: plant, gains, certificate weights, compensation, disturbance, derivative
/// bounds, trajectory and simulation settings, read from the JSON format of INTERFACES.md.
/// Every field not given takes the default documented on it.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "adrcert/gains.h"
#include "adrcert/interconnection.h"
#include "adrcert/paper_certificate.h"
#include "adrcert/plant.h"

namespace adrcert {

/// The compensation h_u of the known dynamics (eq:general:known dynamics compensation).
enum class HuDesign {
  kNone,       ///< h_u = 0.
  kReference,  ///< h_u = fc·tanh(ft·xd')  (the paper's h2).
  kEstimate,   ///< h_u = fc·tanh(ft·ẑ2)   (the paper's h1).
};

struct Compensation {
  DisturbanceCompensation w_c = DisturbanceCompensation::kObserver;  ///< "w_c": true.
  HuDesign h_u = HuDesign::kNone;                                    ///< "h_u": "none".
  Eigen::VectorXd fc;  ///< per axis; default: disturbance.friction.fc (else zeros).
  double ft = 0.0;     ///< default: disturbance.friction.ft (else 0).
};

/// A per-axis signal a·sin(ω t) ("sine") or a ("constant").
struct AxisSignal {
  enum class Type { kSine, kConstant };
  Type type = Type::kSine;
  Eigen::VectorXd amplitude;  ///< per axis.
  Eigen::VectorXd omega;      ///< per axis [rad/s]; zeros for "constant".
};

struct Friction {
  Eigen::VectorXd fc;  ///< Coulomb level per axis, ≥ 0.
  double ft = 1e3;     ///< steepness, > 0 (paper: 1e3).
};

struct Disturbance {
  std::optional<Friction> friction;  ///< h(x2) = fc·tanh(ft·x2) acting on the plant.
  std::optional<AxisSignal> q;       ///< additive q(t).
};

/// Derivative bounds of MATH.md §8 (the paper's Assumptions 2–3); all ≥ 0, default 0.
struct DerivativeBounds {
  double h1a = 0, h1b = 0, h2a = 0, h2b = 0;
  double qz1 = 0, qz2 = 0, qu = 0, qt = 0;
};

struct SimulationSettings {
  enum class Mode { kContinuous, kSampled };
  double t_final = 20.0;  ///< [s], > 0.
  Mode mode = Mode::kContinuous;
  double sample_rate = 1e4;  ///< [Hz], > 0 (used in sampled mode).
  /// Initial state per axis; all default to zeros.
  Eigen::VectorXd x1, x2, u, z1, z2, z3;
};

/// How the gains were given in the file.
enum class GainsForm { kScaled, kPhysical };

struct Scenario {
  std::string source = "<built-in default>";  ///< file name, for messages and reports.
  Plant plant;
  GainsForm gains_form = GainsForm::kScaled;
  ScaledGains scaled;      ///< always set (physical form: by DefaultScaling or the file's
                           ///< "omega"/"kappa").
  PhysicalGains physical;  ///< always set (= ToPhysical(scaled)).
  CertificateWeights weights;
  Compensation compensation;
  Disturbance disturbance;
  DerivativeBounds bounds;
  AxisSignal trajectory;  ///< default: sine, amplitude 1, omega 10 (the paper's xd).
  SimulationSettings simulation;

  [[nodiscard]] int n() const { return plant.n(); }
};

/// The paper's simulation plant (MATH.md §9): n = 1, B = 1, T = 0.1 s, K̄o = (3, 3, 1),
/// K̄c = (1, 2), κ = 0.01, ω = 1, w_c on, xd = sin(10 t).
Scenario DefaultScenario();

/// Parses a scenario from JSON text. `source` names it in messages.
/// @throws std::invalid_argument with one message naming the field, its value and what
///         was expected: malformed JSON (with line and column), unknown keys, wrong types
///         or sizes, and every model check of ValidatePlant, ValidateGains, ValidateWeights.
Scenario ParseScenario(const std::string& json_text, const std::string& source = "<string>");

/// Reads and parses a file. @throws std::invalid_argument also when it cannot be read.
Scenario LoadScenarioFile(const std::string& path);

}  // namespace adrcert
