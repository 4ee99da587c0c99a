#include "adrcert/simulation/simulation.h"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/common/fields.h"
#include "adrcert/numerics/spectral.h"
#include "common/check.h"
#include "loop.h"
#include "model/field_validator.h"

namespace adrcert {

std::string_view ToString(SimulationResult::Status s) {
  // In declaration order: kOk, kDiverged, kIntegratorFailed.
  return NameByIndex(s, {"ok", "diverged", "integrator_failed", "time_limit"});
}

std::vector<std::string> SimulationColumns(int n) {
  static const char* names[10] = {"xd", "x1", "x2", "u", "v", "z1", "z2", "z3", "e1", "e2"};
  std::vector<std::string> c;
  for (int i = 0; i < n; ++i)
    for (const char* nm : names) c.push_back(std::string(nm) + "[" + std::to_string(i) + "]");
  return c;
}

std::string ValidateSimulationSettings(const SimulationSettings& s, int n) {
  using internal::Num;
  // Each field against its declared rule (simulation_settings.h), then the joint limits.
  if (std::string e = internal::FieldValidator::Check(s, "simulation", n); !e.empty()) return e;
  if (s.mode == SimulationSettings::Mode::kSampled && !(s.t_final * s.sample_rate >= 10.0))
    return "simulation.sample_rate = " + Num(s.sample_rate) +
           ": expected at least 10 samples over t_final (" + Num(s.t_final) + " s)";
  return {};
}

std::string SimulationWorkError(const SimulationRequest& req) {
  using internal::Num;
  const SimulationSettings& s = req.settings;
  const double axes = req.plant.n();
  const std::string on_axes = " on " + Num(axes) + (axes == 1 ? " axis" : " axes");
  // A wall-clock budget bounds the time itself: then only the output's size is limited.
  const bool budgeted = std::isfinite(req.control.max_seconds);
  if (!budgeted && s.mode == SimulationSettings::Mode::kSampled) {
    if (const double steps = s.t_final * s.sample_rate * s.substeps * axes;
        steps > ranges::kMaxSampledSteps)
      return "simulation.t_final, sample_rate, substeps = (" + Num(s.t_final) + " s, " +
             Num(s.sample_rate) + " Hz, " + std::to_string(s.substeps) + ")" + on_axes +
             ": expected t_final * sample_rate * substeps * axes <= " +
             Num(ranges::kMaxSampledSteps) + " plant steps (got " + Num(steps) + ")";
  } else if (!budgeted) {
    // ~10 adaptive steps per stiffest time scale at rtol 1e-8 (a 5th-order pair: steps grow
    // like rtol^(-1/5)), and the evaluation grid at ~1/8 of a step a point.
    const internal::StiffestRate stiff = internal::Stiffest(req);
    const double tolerance = std::max(1.0, std::pow(1e-8 / s.rtol, 0.2));
    const double grid = internal::MakeContinuousGrid(req).points(s.t_final);
    const double steps = (10.0 * s.t_final * stiff.rate * tolerance + grid / 8.0) * axes;
    if (!(steps <= ranges::kMaxContinuousSteps))
      return "simulation.t_final = " + Num(s.t_final) + ": the continuous run needs about " +
             internal::Approx(steps) + " integrator steps (" + Num(stiff.rate) + " 1/s from " +
             stiff.what + ", rtol " + Num(s.rtol) + ", " + internal::Approx(grid) +
             " evaluation points" + on_axes +
             "); expected at most " + Num(ranges::kMaxContinuousSteps) +
             ": shorten t_final, raise rtol, or use mode sampled";
  }
  const double per_row = 1.0 + 10.0 * axes;
  if (req.row_sink && s.t_final * s.output_rate * per_row > ranges::kMaxOutputValues)
    return "simulation.t_final, output_rate = (" + Num(s.t_final) + " s, " + Num(s.output_rate) +
           " Hz)" + on_axes + ": expected t_final * output_rate * (1 + 10 axes) <= " +
           Num(ranges::kMaxOutputValues) + " output values";
  if (req.record && !req.row_sink &&
      s.t_final * s.output_rate * per_row > ranges::kMaxRecordedValues)
    return "simulation.t_final, output_rate = (" + Num(s.t_final) + " s, " + Num(s.output_rate) +
           " Hz)" + on_axes + ": expected t_final * output_rate * (1 + 10 axes) <= " +
           Num(ranges::kMaxRecordedValues) + " output values kept in memory";
  return {};
}

SimulationResult Simulate(const SimulationRequest& req) {
  const int n = req.plant.n();
  ValidatePlant(req.plant);
  ValidateGains(req.gains, n, "gains");
  ValidateTrajectory(req.trajectory, n);
  if (const std::string e = ValidateSimulationSettings(req.settings, n); !e.empty())
    throw std::invalid_argument(e);
  if (const std::string e = SimulationWorkError(req); !e.empty()) throw std::invalid_argument(e);
  if (const std::string e = req.control.Validate(); !e.empty()) throw std::invalid_argument(e);
  if (req.plant_at_sample && req.settings.mode != SimulationSettings::Mode::kSampled)
    throw std::invalid_argument(
        "plant_at_sample: set in continuous mode: expected simulation.mode \"sampled\" (the "
        "plant switches at the samples)");
  const SimulationSettings& set = req.settings;
  const internal::Loop L = internal::MakeLoop(req);
  SimulationResult res;
  res.columns = SimulationColumns(n);
  internal::Recorder recorder{req.row_sink ? nullptr : &res, &req.row_sink, {}};
  internal::Recorder* rec = req.record || req.row_sink ? &recorder : nullptr;
  Deadline deadline(req.control);
  internal::Metrics m;
  // Threshold relative to the problem's own size: reference, initial state, and 1.
  const double size =
      std::max({1.0, req.trajectory.Bounds()[0], set.x1.size() ? set.x1.cwiseAbs().maxCoeff() : 0.0,
                set.z1.size() ? set.z1.cwiseAbs().maxCoeff() : 0.0});
  m.Init(n, set.t_final, set.divergence_threshold * size);
  const double w = req.gains.omega;
  const double bnorm = req.plant.B.norm();
  const double block_scale[6] = {1.0, 1.0 / w, bnorm / (w * w), 1.0, 1.0 / w, 1.0 / (w * w)};
  const double dt_out = 1.0 / set.output_rate;

  const internal::RunContext ctx{req, L, m, rec, block_scale, dt_out, &deadline};
  try {
    if (set.mode == SimulationSettings::Mode::kContinuous)
      internal::RunContinuous(ctx, res);
    else
      internal::RunSampled(ctx, res);
  } catch (const internal::Diverged& d) {
    res.status = SimulationResult::Status::kDiverged;
    res.t_end = d.t;
    res.message = d.why;
    return res;
  } catch (const boost::numeric::odeint::odeint_error& e) {  // step size underflow, no progress
    res.status = SimulationResult::Status::kIntegratorFailed;
    res.message = std::string("the integrator stopped: ") + e.what();
    return res;
  }
  // Continuous mode: with h, h_u, q bounded (the scenario's models are), an exactly
  // unstable linear part (docs/theory.md §3) makes the state grow like exp(αt) whatever the run
  // length; such a run is reported as diverged even if it has not yet reached the threshold.
  if (set.mode == SimulationSettings::Mode::kContinuous &&
      res.status == SimulationResult::Status::kOk) {
    const double alpha =
        SpectralAbscissa(InterconnectionMatrix(req.plant, ToPhysical(req.gains), req.w_c));
    if (alpha > 0.0) {
      res.status = SimulationResult::Status::kDiverged;
      res.message = "the linear loop is unstable (spectral abscissa " + internal::Num(alpha) +
                    " 1/s); the state grows like exp(alpha t)";
      return res;
    }
  }
  res.max_abs_e1 = m.max_e1;
  res.tail_max_abs_e1 = m.tail_e1;
  res.tail_max_zeta_bar = m.tail_zeta;
  if (res.status == SimulationResult::Status::kTimeLimit && res.t_end < m.tail_start) {
    // Stopped before the last 25 %: the tail metrics do not exist (NaN, null in JSON).
    res.tail_max_abs_e1.setConstant(std::numeric_limits<double>::quiet_NaN());
    res.tail_max_zeta_bar = std::numeric_limits<double>::quiet_NaN();
  }
  deadline.Report(res.t_end, set.t_final);
  if (!res.ISE.allFinite() || !res.ISC.allFinite()) {
    res.status = SimulationResult::Status::kDiverged;
    res.message = "an integral became non-finite";
  }
  return res;
}

}  // namespace adrcert
