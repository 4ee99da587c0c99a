#pragma once
/// @file disturbance.h
/// The scenario's disturbance models (docs/theory.md §1, §9): the plant's friction h(x2) and an
/// additive exogenous q(t).

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "adrcert/model/loop_model.h"

namespace adrcert {

/// The additive disturbance q(t) = Σ_j a_j ⊙ sin(ω_j t + φ_j): "sine" (one component,
/// optional "phase"), "constant" (ω = 0, φ = π/2) or "sum" ("components": [...]).
struct DisturbanceSignal {
  std::vector<SineComponent> components;
  /// |q| and |q'| bounds per axis: Σ_j |a_j| and Σ_j |a_j| ω_j.
  [[nodiscard]] Eigen::VectorXd AmplitudeBound() const;
  [[nodiscard]] Eigen::VectorXd RateBound() const;
};

/// Coulomb friction h(x2) = −fc·tanh(ft·x2) (docs/theory.md §9): it opposes motion, |h| ≤ fc, and
/// its slope lies in [−fc·ft, 0].
struct Friction {
  Eigen::VectorXd fc;  ///< Coulomb level per axis, ≥ 0.
  double ft = 1e3;     ///< steepness, > 0 (paper: 1e3).
  /// "paper_sign": true flips the plant's friction and every compensation model h_u to the
  /// paper's printed +fc·tanh (anti-friction); for reproducing the paper's plant only.
  FrictionSign sign = FrictionSign::kOpposesMotion;
};

struct Disturbance {
  std::optional<Friction> friction;    ///< h(x2) = −fc·tanh(ft·x2) acting on the plant.
  std::optional<DisturbanceSignal> q;  ///< additive q(t).
};

}  // namespace adrcert
