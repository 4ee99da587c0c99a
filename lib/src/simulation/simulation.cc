#include "adrcert/simulation/simulation.h"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <stdexcept>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/model/fields.h"
#include "adrcert/numerics/spectral.h"
#include "check.h"
#include "loop.h"
#include "model/field_validator.h"

namespace adrcert {

std::string_view ToString(SimulationResult::Status s) {
  // In declaration order: kOk, kDiverged, kIntegratorFailed.
  return NameByIndex(s, {"ok", "diverged", "integrator_failed"});
}

std::string ValidateSimulationSettings(const SimulationSettings& s, int n) {
  using internal::Num;
  // Each field against its declared rule (simulation_settings.h), then the joint limits.
  if (std::string e = internal::FieldValidator::Check(s, "simulation", n); !e.empty()) return e;
  if (s.mode == SimulationSettings::Mode::kSampled && !(s.t_final * s.sample_rate >= 10.0))
    return "simulation.sample_rate = " + Num(s.sample_rate) +
           ": expected at least 10 samples over t_final (" + Num(s.t_final) + " s)";
  if (s.mode == SimulationSettings::Mode::kSampled && s.t_final * s.sample_rate > 1e9)
    return "simulation.sample_rate = " + Num(s.sample_rate) +
           ": expected at most 1e9 samples over t_final";
  if (s.t_final * s.output_rate > 1e7)
    return "simulation.output_rate = " + Num(s.output_rate) + ": expected at most 1e7 output rows";
  return {};
}

SimulationResult Simulate(const SimulationRequest& req) {
  const int n = req.plant.n();
  ValidatePlant(req.plant);
  ValidateGains(req.gains, n, "gains");
  ValidateTrajectory(req.trajectory, n);
  if (const std::string e = ValidateSimulationSettings(req.settings, n); !e.empty())
    throw std::invalid_argument(e);
  const SimulationSettings& set = req.settings;
  const internal::Loop L = internal::MakeLoop(req);
  SimulationResult res;
  res.columns = internal::Columns(n);
  SimulationResult* rec = req.record ? &res : nullptr;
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

  const internal::RunContext ctx{req, L, m, rec, block_scale, dt_out};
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
  // unstable linear part (MATH.md §3) makes the state grow like exp(αt) whatever the run
  // length; such a run is reported as diverged even if it has not yet reached the threshold.
  if (set.mode == SimulationSettings::Mode::kContinuous) {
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
  if (!res.ISE.allFinite() || !res.ISC.allFinite()) {
    res.status = SimulationResult::Status::kDiverged;
    res.message = "an integral became non-finite";
  }
  return res;
}

}  // namespace adrcert
