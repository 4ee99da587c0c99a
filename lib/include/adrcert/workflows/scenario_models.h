#pragma once
/// @file scenario_models.h
/// A Scenario taken apart into what the analyses and the simulator consume: the loop's
/// nonlinear models, the simulation request and the inputs of the perturbation bounds.

#include <optional>

#include "adrcert/analysis/bound_inputs.h"
#include "adrcert/analysis/robust_loop.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/analysis/sampled_value_bound.h"
#include "adrcert/analysis/value_bound.h"
#include "adrcert/model/loop_model.h"
#include "adrcert/model/scenario.h"
#include "adrcert/simulation/simulation.h"

namespace adrcert {

/// Checks every field of a scenario built in code against the rules the scenario reader
/// applies (sizes, model/valid_ranges.h, Hurwitz gains, positive definite weights, the
/// simulation's work limits). The workflows call it first.
/// @throws std::invalid_argument naming the field ("plant.T[0]", "disturbance.q…"), the
///         value and the valid range.
void ValidateScenario(const Scenario& scenario);

/// The scenario's sampled loop (docs/theory.md §10) when `simulation.mode` is "sampled": period
/// 1/sample_rate, its observer discretization and delay; empty in continuous mode.
std::optional<SampledLoop> SampledLoopOf(const Scenario& scenario);

/// The scenario's models: disturbance.friction as h(x2); compensation.h_u as h1 (estimate,
/// from ẑ2) or h2 (reference, from xd'), with the compensation's fc, ft; disturbance.q.
LoopModel MakeLoopModel(const Scenario& scenario);

/// The request for a scenario (its plant, gains, models, trajectory and settings).
SimulationRequest MakeSimulationRequest(const Scenario& scenario);

/// From the scenario's `bounds` when given, else from its models (docs/theory.md §8): the
/// friction −fc·tanh(ft·b) has |∂/∂b| ≤ fc·ft; the compensation model is h1 (estimate) or
/// h2 (reference); plant friction not matched by the model (a different fc, or h_u none)
/// goes to q with qz2 = |fc_plant − fc_model|·ft; a sine q gives qt = ‖(Σ|a|ω)_i‖.
BoundInputs DeriveBoundInputs(const Scenario& scenario);

/// The value bounds of docs/theory.md §12 from the scenario's models: |xd''_i| from the
/// trajectory, |h + q| ≤ fc + Σ|a| (friction level plus q's amplitude), |h_u| ≤ the
/// compensation's fc; the δ-split slopes fc·ft when the plant's friction opposes motion,
/// with h(xd') merged into the feedforward channel when h_u is "reference" with the plant's
/// own fc and ft. The derivative-route reference norms are left to the caller.
ValueBoundInputs DeriveValueBoundInputs(const Scenario& scenario);

/// The same bounds for the sampled loop (sampled_value_bound.h): those of
/// DeriveValueBoundInputs, |xd'| from the trajectory and the encoder's step.
SampledValueInputs DeriveSampledValueInputs(const Scenario& scenario);

/// The parameter box of the robust analyses (docs/theory.md §11). With `uncertainty.B_scale`:
/// B = diag(s)·B_model for s in it (one common s for a single pair); without: the plant's
/// B (s ≡ 1). With `uncertainty.T`: that range; with an `uncertainty` field but no T: the
/// plant's T; without the field: every lag in [0, T] (the paper's T-monotone claim). A
/// plant friction gives the slope range [0, fc·ft] (printed sign: [−fc·ft, 0]); h_u
/// "estimate" gives the compensation's [0, fc_u·ft_u] likewise; w_c from the compensation.
RobustBox RobustBoxOf(const Scenario& scenario);

}  // namespace adrcert
