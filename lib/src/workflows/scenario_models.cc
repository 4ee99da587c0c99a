#include "adrcert/workflows/scenario_models.h"

#include <stdexcept>
#include <string>

#include "adrcert/model/valid_ranges.h"
#include "common/check.h"
#include "model/field_validator.h"

namespace adrcert {

void ValidateScenario(const Scenario& s) {
  using internal::CheckRange;
  using internal::CheckVectorRange;
  using internal::CheckVectorSize;
  ValidatePlant(s.plant);
  const int n = s.n();
  ValidateGains(s.gains, n, "gains");
  ValidateWeights(s.weights, n);
  ValidateTrajectory(s.trajectory, n);
  if (const auto& f = s.disturbance.friction) {
    CheckVectorSize(f->fc, n, "disturbance.friction.fc");
    CheckVectorRange(f->fc, "disturbance.friction.fc", ranges::kLevel);
    CheckRange(f->ft, "disturbance.friction.ft", ranges::kSteepness);
  }
  if (const auto& q = s.disturbance.q) {
    if (q->components.empty())
      internal::Fail("disturbance.q.components", "empty", "at least one component");
    for (std::size_t c = 0; c < q->components.size(); ++c) {
      const std::string p = "disturbance.q.components[" + std::to_string(c) + "]";
      const SineComponent& k = q->components[c];
      CheckVectorSize(k.amplitude, n, p + ".amplitude");
      CheckVectorSize(k.omega, n, p + ".omega");
      CheckVectorSize(k.phase, n, p + ".phase");
      CheckVectorRange(k.amplitude, p + ".amplitude", ranges::kAmplitude);
      CheckVectorRange(k.omega, p + ".omega", ranges::kFrequency);
      // "constant" is stored with φ = π/2 (sin = 1), inside kPhase.
      CheckVectorRange(k.phase, p + ".phase", ranges::kPhase);
    }
  }
  CheckVectorSize(s.compensation.fc, n, "compensation.fc");
  CheckVectorRange(s.compensation.fc, "compensation.fc", ranges::kLevel);
  if (s.compensation.h_u != HuDesign::kNone)
    CheckRange(s.compensation.ft, "compensation.ft", ranges::kSteepness);
  if (std::string e = internal::FieldValidator::Check(s.bounds, "bounds", n); !e.empty())
    throw std::invalid_argument(e);
  if (std::string e = ValidateSimulationSettings(s.simulation, n); !e.empty())
    throw std::invalid_argument(e);
  if (s.uncertainty) ValidateUncertainty(*s.uncertainty, s.plant);
}

namespace {
using Eigen::VectorXd;

// |xd^(k)| per axis (Trajectory::Bounds of each axis alone).
VectorXd AxisBounds(const Scenario& s, int k) {
  VectorXd b(s.n());
  for (int i = 0; i < s.n(); ++i)
    b[i] = Trajectory({s.trajectory.axes()[i]}).Bounds()[static_cast<std::size_t>(k)];
  return b;
}

// The fc·ft slope of a friction model, per axis maximum.
double Slope(const VectorXd& fc, double ft) {
  return fc.size() ? fc.cwiseAbs().maxCoeff() * ft : 0.0;
}
}  // namespace

std::optional<SampledLoop> SampledLoopOf(const Scenario& s) {
  if (s.simulation.mode != SimulationSettings::Mode::kSampled) return std::nullopt;
  return SampledLoop{1.0 / s.simulation.sample_rate, s.simulation.observer, s.simulation.delay};
}

LoopModel MakeLoopModel(const Scenario& s) {
  LoopModel m;
  // The compensation mirrors the plant's friction model, sign included (docs/theory.md §9).
  const FrictionSign sign =
      s.disturbance.friction ? s.disturbance.friction->sign : FrictionSign::kOpposesMotion;
  if (s.disturbance.friction)
    m.h = FrictionFunction(s.disturbance.friction->fc, s.disturbance.friction->ft, sign);
  switch (s.compensation.h_u) {
    case HuDesign::kNone:
      break;
    case HuDesign::kReference:
      m.h2 = FrictionFunction(s.compensation.fc, s.compensation.ft, sign);
      break;
    case HuDesign::kEstimate:
      m.h1 = FrictionFunction(s.compensation.fc, s.compensation.ft, sign);
      break;
  }
  if (s.disturbance.q) m.q = SumOfSines(s.disturbance.q->components);
  return m;
}

SimulationRequest MakeSimulationRequest(const Scenario& s) {
  ValidateScenario(s);
  SimulationRequest r;
  r.plant = s.plant;
  r.gains = s.gains;
  r.w_c = s.compensation.w_c;
  r.model = MakeLoopModel(s);
  r.trajectory = s.trajectory;
  r.settings = s.simulation;
  return r;
}

BoundInputs DeriveBoundInputs(const Scenario& s) {
  BoundInputs in;
  const int n = s.n();
  const auto tb = s.trajectory.Bounds();
  in.xb1 = tb[1];
  in.xb2 = tb[2];
  in.xb3 = tb[3];
  in.xd3 = AxisBounds(s, 3);
  if (s.bounds_given) {
    in.d = s.bounds;
    in.source = "scenario";
    in.z3rate = VectorXd::Constant(n, s.bounds.qt);
  } else {
    in.source = "models";
    DerivativeBounds& d = in.d;
    const bool has_friction = s.disturbance.friction.has_value();
    const VectorXd fcp = has_friction ? s.disturbance.friction->fc : VectorXd::Zero(n);
    const double ftp = has_friction ? s.disturbance.friction->ft : 0.0;
    const double model_slope = Slope(s.compensation.fc, s.compensation.ft);
    if (s.compensation.h_u == HuDesign::kReference) d.h2b = model_slope;
    if (s.compensation.h_u == HuDesign::kEstimate) d.h1b = model_slope;
    // Plant friction not represented by the known-dynamics model acts as part of q.
    if (has_friction) {
      if (s.compensation.h_u == HuDesign::kNone)
        d.qz2 += Slope(fcp, ftp);
      else if (ftp == s.compensation.ft)
        d.qz2 += Slope(fcp - s.compensation.fc, ftp);
      else
        d.qz2 += Slope(fcp, ftp) + model_slope;
    }
    in.z3rate = VectorXd::Zero(n);
    if (s.disturbance.q) {
      in.z3rate = s.disturbance.q->RateBound();
      d.qt = in.z3rate.norm();
    }
  }
  const DerivativeBounds& d = in.d;
  in.exogenous =
      d.h1a == 0 && d.h1b == 0 && d.h2a == 0 && d.h2b == 0 && d.qz1 == 0 && d.qz2 == 0 && d.qu == 0;
  return in;
}

ValueBoundInputs DeriveValueBoundInputs(const Scenario& s) {
  ValueBoundInputs in;
  const int n = s.n();
  in.feedforward = AxisBounds(s, 2);
  const VectorXd q = s.disturbance.q ? s.disturbance.q->AmplitudeBound() : VectorXd::Zero(n);
  const std::optional<Friction>& f = s.disturbance.friction;
  const VectorXd fc = f ? f->fc : VectorXd::Zero(n);
  in.plant = fc + q;
  in.compensation =
      s.compensation.h_u == HuDesign::kNone ? VectorXd::Zero(n) : VectorXd(s.compensation.fc);
  in.feedforward_rate = AxisBounds(s, 3);
  // |d/dt fc·tanh(ft·xd')| ≤ fc·ft·|xd''| for the reference-based h_u.
  if (s.compensation.h_u == HuDesign::kReference)
    in.compensation_rate = s.compensation.fc.cwiseProduct(in.feedforward) * s.compensation.ft;
  if (f && f->sign == FrictionSign::kOpposesMotion && f->fc.maxCoeff() > 0.0) {
    in.slope = f->fc * f->ft;
    const bool mirror = s.compensation.h_u == HuDesign::kReference && s.compensation.ft == f->ft &&
                        s.compensation.fc == f->fc;
    in.split_feedforward = mirror ? VectorXd(in.feedforward + fc) : in.feedforward;
    in.split_plant = mirror ? q : in.plant;
    in.split_compensation = mirror ? VectorXd::Zero(n) : in.compensation;
  }
  return in;
}

SampledValueInputs DeriveSampledValueInputs(const Scenario& s) {
  const ValueBoundInputs v = DeriveValueBoundInputs(s);
  SampledValueInputs in;
  in.xd1 = AxisBounds(s, 1);
  in.xd2 = v.feedforward;
  in.xd3 = v.feedforward_rate;
  in.plant = v.plant;
  in.compensation = v.compensation;
  in.compensation_rate =
      v.compensation_rate.size() ? v.compensation_rate : VectorXd(VectorXd::Zero(s.n()));
  in.encoder_step = s.simulation.encoder_step();
  return in;
}

RobustBox RobustBoxOf(const Scenario& s) {
  const int n = s.n();
  RobustBox b;
  b.B_model = s.plant.B_model;
  b.w_c = s.compensation.w_c;
  const std::optional<Uncertainty>& u = s.uncertainty;
  if (u && u->has_B_scale()) {
    b.B_ref = s.plant.B_model;
    b.s_common = u->B_scale_lo.size() == 1;
    b.s_lo = b.s_common ? VectorXd::Constant(n, u->B_scale_lo[0]) : u->B_scale_lo;
    b.s_hi = b.s_common ? VectorXd::Constant(n, u->B_scale_hi[0]) : u->B_scale_hi;
  } else {
    b.B_ref = s.plant.B;
    b.s_lo = b.s_hi = VectorXd::Ones(n);
  }
  if (u && u->has_T()) {
    b.T_lo = u->T_lo;
    b.T_hi = u->T_hi;
  } else {
    b.T_lo = u ? s.plant.T : VectorXd::Zero(n);
    b.T_hi = s.plant.T;
  }
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi = VectorXd::Zero(n);
  FrictionSign sign = FrictionSign::kOpposesMotion;
  if (const auto& f = s.disturbance.friction) {
    sign = f->sign;
    const VectorXd slope = f->fc * f->ft;
    (sign == FrictionSign::kOpposesMotion ? b.friction_hi : b.friction_lo) =
        sign == FrictionSign::kOpposesMotion ? slope : VectorXd(-slope);
  }
  if (s.compensation.h_u == HuDesign::kEstimate) {
    // −h_u(ẑ2) = ±fc·tanh(ft·ẑ2): slope in [0, fc·ft] (friction's sign), mirrored otherwise.
    const VectorXd slope = s.compensation.fc * s.compensation.ft;
    if (sign == FrictionSign::kOpposesMotion)
      b.compensation_hi = slope;
    else
      b.compensation_lo = -slope;
  }
  return b;
}

}  // namespace adrcert
