#pragma once
/// @file valid_ranges.h
/// The valid range of every number a scenario (or a CLI flag) gives, in one place, with the
/// reason for each end. The table "Valid ranges" of docs/json.md is this file. A value outside
/// its range is refused with one message naming the field, the value and the range; inside
/// the ranges every derived quantity the analyses form — the physical gains K3 = K̄3 ω³ and
/// Kp = K̄p (κω)², the loop matrix entries 1/T, K·B, the squares that Lyapunov solves and
/// the bounds take, amplitudes times ω³ — stays a normal double with at least 1e30 of room
/// below overflow, so no answer is the artefact of an overflow or an underflow.

#include "adrcert/common/fields.h"

namespace adrcert::ranges {

/// plant.T [s]: 1 ns … 10⁴ s. ωT is what matters (docs/theory.md §6); together with the ω range
/// this keeps ωT in [1e-15, 1e13] and 1/T, T·ω³ representable.
inline constexpr NumberRule kTimeConstant = NumberRule::Closed(1e-9, 1e4, "[s]");

/// uncertainty.B_scale: the true gain s·B0 within three decades of the model (s > 0: an
/// input gain of unknown sign is not a control problem these certificates address).
inline constexpr NumberRule kBScale = NumberRule::Closed(1e-3, 1e3);

/// gains.omega [rad/s] (and every ω a command searches): ω³ and the Lyapunov solves'
/// ω⁶-sized entries stay below 1e60.
inline constexpr NumberRule kOmega = NumberRule::Closed(1e-6, 1e9, "[rad/s]");

/// gains.kappa: the controller bandwidth κω shares ω's range; κ beyond 1e3 puts the
/// controller far above the observer, where the design is meaningless.
inline constexpr NumberRule kKappa = NumberRule::Closed(1e-6, 1e3);

/// Scaled gains K̄1 … K̄3, K̄p, K̄d (gains.observer, gains.controller): within six decades
/// of the bandwidth form's (3, 3, 1) and (1, 2).
inline constexpr NumberRule kScaledGain = NumberRule::Closed(1e-6, 1e6);

/// Physical gains Kp, Kd, K1, K2, K3: positive and below 1e60 (K3 = K̄3 ω³ at the largest
/// ω and K̄ is 1e33); their scaled form must then lie in kScaledGain at the derived ω, κ.
inline constexpr NumberRule kPhysicalGain = NumberRule::Closed(1e-300, 1e60);

/// Entries of plant.B, plant.B_model: |B_ij| ≤ 1e8, and the largest singular value ≥ 1e-8
/// (kMinInputMatrixNorm). The exact and certified verdicts do not depend on the scale of B
/// when B_model = B, but the Lyapunov bounds and the ζ̄ scaling carry ‖B‖ and ‖B‖⁻¹; beyond
/// this range their double-precision evaluation loses every digit.
inline constexpr NumberRule kInputMatrixEntry = NumberRule::Magnitude(1e8);
inline constexpr double kMinInputMatrixNorm = 1e-8;

/// Positions, amplitudes and levels (trajectory amplitude/from/to, q amplitudes, friction
/// fc, compensation fc, initial states, noise_std), in the plant's units: |x| ≤ 1e15, so
/// that amplitude · ω³ (the reference's third derivative enters the bounds) stays < 1e60.
inline constexpr NumberRule kAmplitude = NumberRule::Magnitude(1e15);
inline constexpr NumberRule kLevel = NumberRule::Closed(0.0, 1e15);

/// Signal frequencies [rad/s] (trajectory.omega, q omega): 0 … 1e9, ω's range.
inline constexpr NumberRule kFrequency = NumberRule::Closed(0.0, 1e9, "[rad/s]");

/// Phases [rad]: |φ| ≤ 1e6, where sin still resolves the phase to 1e-10 rad.
inline constexpr NumberRule kPhase = NumberRule::Magnitude(1e6, "[rad]");

/// Friction and compensation steepness ft [1/(rad/s)]: 1e-9 … 1e9 (the slope fc·ft stays
/// below 1e24).
inline constexpr NumberRule kSteepness = NumberRule::Closed(1e-9, 1e9, "[s/rad]");

/// Times [s] of a run and of a move: t_final, trajectory.duration 1e-6 … 1e6 s (11.6 days);
/// trajectory.start |t| ≤ 1e6 s.
inline constexpr NumberRule kDuration = NumberRule::Closed(1e-6, 1e6, "[s]");
inline constexpr NumberRule kStartTime = NumberRule::Magnitude(1e6, "[s]");

/// Derivative bounds (bounds.*): 0 … 1e30 (the products with P's entries stay < 1e100).
inline constexpr NumberRule kDerivativeBound = NumberRule::Closed(0.0, 1e30);

/// Integrator tolerances: rtol in [1e-13, 0.1] (below 1e-13, about 500 ε, the adaptive step
/// cannot meet it and stalls); atol in [1e-20, 1e20].
inline constexpr NumberRule kRelativeTolerance = NumberRule::Closed(1e-13, 0.1);
inline constexpr NumberRule kAbsoluteTolerance = NumberRule::Closed(1e-20, 1e20);

/// Sample rate [Hz] 1e-3 … 1e8 and output rate [Hz] 1e-6 … 1e7. Their products with t_final
/// are bounded too (kMaxSampledSteps, kMaxOutputValues).
inline constexpr NumberRule kSampleRate = NumberRule::Closed(1e-3, 1e8, "[Hz]");
inline constexpr NumberRule kOutputRate = NumberRule::Closed(1e-6, 1e7, "[Hz]");

/// divergence_threshold: 1 … 1e100 (times the problem's size; the state squares stay finite).
inline constexpr NumberRule kDivergenceThreshold = NumberRule::Closed(1.0, 1e100);

/// Certificate weights Qc, Qo: entries |q| ≤ 1e12, and condition number ≤ 1e12.
inline constexpr NumberRule kWeightEntry = NumberRule::Magnitude(1e12);
inline constexpr double kMaxWeightCondition = 1e12;

/// The simulator's work (simulation.h, SimulationWorkError), each limit a run of about
/// 20–45 s of one core here at its bound:
/// - sampled mode: samples × substeps × axes ≤ 2e8 plant steps (~20 s);
/// - continuous mode: an upper estimate of the adaptive steps, 10 per stiffest time scale,
///   t_final × (stiffest rate: 3ω, 1/T, the reference and disturbance frequencies, a
///   friction slope fc·ft) × (1e-8/rtol)^(1/5) × 10, plus one step per 8 evaluation-grid
///   points, times the axes, ≤ 1e8 integrator steps (~45 s where a loop kept excited
///   attains the estimate; a loop whose fast modes have decayed takes fewer steps);
/// - output: streamed rows × values per row (1 + 10 per axis) ≤ 1e8 (~20 s, 1.4 GB of CSV);
///   rows kept in memory (the library's `record`, Python's rows) ≤ 2e7 values (~200 MB).
inline constexpr double kMaxSampledSteps = 2e8;
inline constexpr double kMaxContinuousSteps = 1e8;
inline constexpr double kMaxOutputValues = 1e8;
inline constexpr double kMaxRecordedValues = 2e7;

}  // namespace adrcert::ranges
