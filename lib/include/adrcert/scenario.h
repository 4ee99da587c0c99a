#pragma once
/// @file scenario.h
/// A scenario: plant, gains, certificate weights, compensation, disturbance, derivative
/// bounds, trajectory and simulation settings, read from the JSON format of INTERFACES.md.
/// Every field not given takes the default documented on it.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "adrcert/gains.h"
#include "adrcert/interconnection.h"
#include "adrcert/loop_model.h"
#include "adrcert/paper_certificate.h"
#include "adrcert/plant.h"
#include "adrcert/trajectory.h"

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

/// The additive disturbance q(t) = Σ_j a_j ⊙ sin(ω_j t + φ_j): "sine" (one component,
/// optional "phase"), "constant" (ω = 0, φ = π/2) or "sum" ("components": [...]).
struct DisturbanceSignal {
  std::vector<SineComponent> components;
  /// |q| and |q'| bounds per axis: Σ_j |a_j| and Σ_j |a_j| ω_j.
  [[nodiscard]] Eigen::VectorXd AmplitudeBound() const;
  [[nodiscard]] Eigen::VectorXd RateBound() const;
};

struct Friction {
  Eigen::VectorXd fc;  ///< Coulomb level per axis, ≥ 0.
  double ft = 1e3;     ///< steepness, > 0 (paper: 1e3).
};

struct Disturbance {
  std::optional<Friction> friction;    ///< h(x2) = fc·tanh(ft·x2) acting on the plant.
  std::optional<DisturbanceSignal> q;  ///< additive q(t).
};

/// Derivative bounds of MATH.md §8 (the paper's Assumptions 2–3); all ≥ 0, default 0.
struct DerivativeBounds {
  double h1a = 0, h1b = 0, h2a = 0, h2b = 0;
  double qz1 = 0, qz2 = 0, qu = 0, qt = 0;
};

struct SimulationSettings {
  enum class Mode { kContinuous, kSampled };
  enum class Discretization { kZeroOrderHold, kForwardEuler };
  double t_final = 20.0;          ///< "t_final" [s], > 0.
  Mode mode = Mode::kContinuous;  ///< "mode": "continuous" or "sampled".
  double rtol = 1e-8;        ///< "rtol": continuous mode's relative error tolerance, in (0, 0.1].
  double atol = 1e-10;       ///< "atol": its absolute tolerance, > 0.
  double sample_rate = 1e4;  ///< "sample_rate" [Hz], > 0 (sampled mode).
  /// "observer": "zoh" (exact zero-order-hold discretization) or "euler" (forward Euler).
  Discretization observer = Discretization::kZeroOrderHold;
  bool delay = false;          ///< "delay": one-sample computation delay of v.
  int encoder_bits = 0;        ///< "encoder_bits": quantize x1 to 2π/2^bits; 0 = none.
  double noise_std = 0.0;      ///< "noise_std": Gaussian measurement noise on x1 [rad].
  unsigned seed = 1;           ///< "seed" of the noise generator.
  int substeps = 1;            ///< "substeps": RK4 steps of the plant per sample.
  double output_rate = 100.0;  ///< "output_rate" [Hz] of the CSV time series.
  /// "divergence_threshold": the run is "diverged" once an entry of the bandwidth-normalized
  /// state [x1, x2/ω, ‖B‖u/ω², ẑ1, ẑ2/ω, ẑ3/ω²] exceeds this times max(1, x_b0, |x1(0)|,
  /// |ẑ1(0)|), or any entry is not finite.
  double divergence_threshold = 1e8;
  /// "initial": state per axis; all default to zeros.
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
  bool bounds_given = false;  ///< the file had a "bounds" object (else derived from models).
  Trajectory trajectory;      ///< default: sine, amplitude 1, omega 10 (the paper's xd).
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
