#pragma once
/// @file simulation.h
/// The full nonlinear cascade loop of docs/theory.md §1 — plant, input lag, extended state
/// observer with model gain B0, control law with w_c = ẑ3 or off, compensation h_u — in
/// continuous time (Boost.Odeint, adaptive Dormand–Prince 5(4) with dense output, or
/// Runge–Kutta–Fehlberg 7(8)) or as firmware runs it (controller and observer at a sample
/// rate, observer discretized by exact zero-order hold or forward Euler, plant integrated
/// between samples by Odeint's RK4 with the held v; optional one-sample delay, encoder
/// quantization and seeded Gaussian measurement noise).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/model/gains.h"
#include "adrcert/model/loop_model.h"
#include "adrcert/model/plant.h"
#include "adrcert/model/trajectory.h"
#include "adrcert/numerics/run_control.h"
#include "adrcert/model/simulation_settings.h"

namespace adrcert {

/// Which Odeint stepper the continuous mode uses.
enum class ContinuousIntegrator {
  kDopri5,  ///< runge_kutta_dopri5, controlled, dense output (default).
  kRkf78,   ///< runge_kutta_fehlberg78, controlled (an independent check).
};

struct SimulationResult {
  enum class Status {
    kOk,                ///< ran to t_final.
    kDiverged,          ///< a state entry became non-finite or exceeded divergence_threshold at
                        ///< t_end; in continuous mode also when the loop's linear part is exactly
                        ///< unstable (α > 0, docs/theory.md §3), since with bounded h, h_u, q the state
                        ///< then grows like exp(αt) (t_end = t_final).
    kIntegratorFailed,  ///< Odeint gave up (step size underflow, no progress) at t_end;
                        ///< `message` has its reason. Metrics are not set.
    kTimeLimit,         ///< stopped at control.max_seconds at t_end < t_final; the metrics
                        ///< cover [0, t_end] (the tail ones only if t_end reached the tail).
  };
  Status status = Status::kOk;
  double t_end = 0.0;
  std::string message;  ///< why it diverged (empty when ok).
  // Metrics (per axis, valid when status is kOk):
  Eigen::VectorXd ISE;              ///< ∫ e1² dt over the run.
  Eigen::VectorXd ISC;              ///< ∫ v² dt over the run.
  Eigen::VectorXd max_abs_e1;       ///< max |e1| over the run.
  Eigen::VectorXd tail_max_abs_e1;  ///< max |e1| over the last 25 % of the run.
  double tail_max_zeta_bar = 0.0;  ///< max ‖ζ̄‖ over the last 25 %, ζ̄ = S[e; z − ẑ; v − u]
                                   ///< with the true total disturbance z3 = q + h − h_u.
  int steps = 0;  ///< integrator steps (continuous; 0 after a time limit) or samples taken.
  /// Time series at the output rate when requested: times, and one row per time with
  /// columns `columns` (per axis i: xd, x1, x2, u, v, z1, z2, z3, e1, e2).
  std::vector<double> times;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct SimulationRequest {
  Plant plant;
  ScaledGains gains;  ///< physical gains follow from it; ω, κ also scale ζ̄.
  DisturbanceCompensation w_c = DisturbanceCompensation::kObserver;
  LoopModel model;
  Trajectory trajectory;
  SimulationSettings settings;
  ContinuousIntegrator integrator = ContinuousIntegrator::kDopri5;
  bool record = false;  ///< fill times/rows at settings.output_rate.
  /// When set, each output row (time, then the `columns` values) goes here as it is
  /// computed instead of into times/rows, so that long series need no memory (the CLI
  /// streams its CSV this way). Called on the simulating thread.
  std::function<void(double t, const std::vector<double>& row)> row_sink;
  /// Sampled mode only: when set, called at every sample k = 0, 1, … with the plant's B and
  /// T (preset to plant.B, plant.T) to set the plant that holds over [kh, (k+1)h] — a plant
  /// drifting inside an uncertainty box, the switched loop of docs/theory.md §10 ("One V for
  /// the switched sampled loop"). The observer and the law keep B_model; the state is
  /// continuous across a switch. A B of another size, or a T not finite and > 0 on every
  /// axis, stops the run with std::invalid_argument naming `plant_at_sample`.
  std::function<void(long long k, Eigen::MatrixXd& B, Eigen::VectorXd& T)> plant_at_sample;
  /// Wall-clock budget and progress (progress in simulated seconds of t_final). Past the
  /// budget the run stops at the next sample or evaluation point with status kTimeLimit.
  RunControl control;
};

/// "ok", "diverged", "integrator_failed", "time_limit".
std::string_view ToString(SimulationResult::Status s);

/// The names of a row's columns for n axes: per axis i, xd[i], x1[i], x2[i], u[i], v[i],
/// z1[i], z2[i], z3[i], e1[i], e2[i].
std::vector<std::string> SimulationColumns(int n);

/// Runs the simulation. Divergence is a status, not an exception.
/// @throws std::invalid_argument when sizes disagree or the settings are invalid.
SimulationResult Simulate(const SimulationRequest& request);

/// Checks the settings against their rules (simulation_settings.h, model/valid_ranges.h);
/// empty when valid, else the message naming the field.
std::string ValidateSimulationSettings(const SimulationSettings& s, int n);

/// The work limits of one run (model/valid_ranges.h), each about 20 s at its bound:
/// sampled mode t_final · sample_rate · substeps · axes ≤ kMaxSampledSteps; continuous mode
/// the estimated integrator steps (from the stiffest rate — observer, lag, reference or
/// disturbance frequency, friction slope fc·ft —, rtol, the evaluation grid and the axes)
/// ≤ kMaxContinuousSteps; streamed rows × values ≤ kMaxOutputValues, recorded ones
/// ≤ kMaxRecordedValues. With a finite control.max_seconds the run's time is bounded by the
/// budget instead, and only the output limits apply. Empty when within them, else the
/// message naming the fields.
std::string SimulationWorkError(const SimulationRequest& request);

}  // namespace adrcert
