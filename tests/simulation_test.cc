#include "adrcert/simulation/simulation.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <functional>
#include <random>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/model/scaling.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/workflows/scenario_models.h"
#include "simulation/loop.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

Trajectory Zero(int n) {
  AxisTrajectory a;
  a.type = AxisTrajectory::Type::kConstant;
  a.amplitude = 0.0;
  return Trajectory(std::vector<AxisTrajectory>(n, a));
}

SimulationRequest LinearRequest(const Plant& plant, const ScaledGains& g, double t_final) {
  SimulationRequest r;
  r.plant = plant;
  r.gains = g;
  r.trajectory = Zero(plant.n());
  r.settings.t_final = t_final;
  const int n = plant.n();
  r.settings.x1 = VectorXd::Constant(n, 1.0);
  r.settings.x2 = r.settings.u = r.settings.z1 = r.settings.z2 = r.settings.z3 = VectorXd::Zero(n);
  return r;
}

// ζ̄ at a recorded row for xd = 0, h = q = 0 (z3 = 0).
VectorXd ZetaBar(const SimulationResult& r, std::size_t k, int n, const VectorXd& S) {
  VectorXd z(6 * n);
  for (int i = 0; i < n; ++i) {
    const double* row = &r.rows[k][10 * i];  // xd x1 x2 u v z1 z2 z3 e1 e2
    const double x1 = row[1], x2 = row[2], u = row[3], v = row[4];
    const double values[6] = {-x1, -x2, x1 - row[5], x2 - row[6], -row[7], v - u};
    for (int b = 0; b < 6; ++b) z[b * n + i] = values[b];
  }
  return S.asDiagonal() * z;
}

TEST(Simulation, LyapunovDerivativeAlongTrajectoriesEqualsQY1Form) {
  // docs/theory.md §6: in the linear case V' = −½ ω ζ̄ᵀ Q_Y1 ζ̄ for V = ½ ζ̄ᵀ diag(P̄c, P̄o, I) ζ̄, for
  // any P̄c, P̄o. V' from differences of the simulated V(t) (4th-order central).
  std::mt19937 rng(9);
  for (int trial = 0; trial < 3; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    ScaledGains g = testing::RandomScaledGains(rng, n);
    g.omega = 0.5 / plant.T.maxCoeff();
    SimulationRequest req = LinearRequest(plant, g, 2.0 / g.omega);
    req.settings.rtol = 1e-12;
    req.settings.atol = 1e-14;
    req.settings.output_rate = 2000.0 * g.omega;
    req.record = true;
    const SimulationResult r = Simulate(req);
    ASSERT_EQ(r.status, SimulationResult::Status::kOk) << r.message << " at " << r.t_end;
    const ScaledLyapunovPair lp = SolveScaledLyapunov(g, IdentityWeights(n));
    const MatrixXd P = testing::BlockP(lp.Pc, lp.Po);
    const MatrixXd Q = QY1Matrix(plant, g, lp.Pc, lp.Po);
    const VectorXd S = ErrorScalingDiagonal(n, g.omega, g.kappa);
    const double dt = r.times[1] - r.times[0];
    auto V = [&](std::size_t k) {
      const VectorXd z = ZetaBar(r, k, n, S);
      return 0.5 * z.dot(P * z);
    };
    double worst = 0.0, scale = 0.0;
    for (std::size_t k = 2; k + 2 < r.rows.size(); k += 50) {
      const double dV = (V(k - 2) - 8 * V(k - 1) + 8 * V(k + 1) - V(k + 2)) / (12 * dt);
      const VectorXd z = ZetaBar(r, k, n, S);
      const double pred = -0.5 * g.omega * z.dot(Q * z);
      worst = std::max(worst, std::abs(dV - pred));
      scale = std::max(scale, std::abs(pred));
    }
    EXPECT_LE(worst, 1e-5 * scale) << "trial " << trial;
  }
}

TEST(Simulation, StableDecaysUnstableDiverges) {
  // The sign of the exact spectral abscissa (docs/theory.md §3) decides what the simulation does.
  std::mt19937 rng(123);
  int stable = 0, unstable = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + trial % 2;
    const Plant plant = testing::RandomPlant(rng, n);
    ScaledGains g = testing::RandomScaledGains(rng, n);
    g.omega = testing::LogUniform(rng, 0.3, 30.0) / plant.T.maxCoeff();
    const double alpha =
        AnalyzeExactStability(plant, ToPhysical(g), DisturbanceCompensation::kObserver)
            .spectral_abscissa;
    const double rho = SpectralAbscissa(
        -InterconnectionMatrix(plant, ToPhysical(g), DisturbanceCompensation::kObserver));
    if (std::abs(alpha) < 1e-3 * std::abs(rho)) continue;  // too close to the boundary to tell
    SimulationRequest req = LinearRequest(plant, g, std::min(25.0 / std::abs(alpha), 2e3));
    req.settings.divergence_threshold = 1e6;
    req.settings.rtol = 1e-9;
    const SimulationResult r = Simulate(req);
    if (alpha < 0) {
      ++stable;
      ASSERT_EQ(r.status, SimulationResult::Status::kOk)
          << trial << ": " << r.message << " at " << r.t_end;
      EXPECT_LT(r.tail_max_abs_e1.maxCoeff(), 1e-3) << trial;  // from |e1(0)| = 1
    } else {
      ++unstable;
      EXPECT_EQ(r.status, SimulationResult::Status::kDiverged) << trial;
      EXPECT_GT(r.t_end, 0.0);
      EXPECT_EQ(r.ISE.size(), 0);
    }
  }
  EXPECT_GT(stable, 5);
  EXPECT_GT(unstable, 3);
}

Scenario Nonlinear() {
  // Two coupled axes, tanh friction, reference-based h_u, sine q(t), sine reference.
  return ParseScenario(R"({
    "plant": {"B": [[0.2, 0.03], [0.01, 0.0333333]], "T": [0.002, 0.003]},
    "gains": {"omega": 60, "kappa": 0.2},
    "compensation": {"h_u": "reference", "fc": [0.4, 0.1], "ft": 1000},
    "disturbance": {"friction": {"fc": [0.5, 0.15], "ft": 1000},
                    "q": {"type": "sine", "amplitude": [0.2, 0.05], "omega": [3, 7]}},
    "trajectory": {"type": "sine", "amplitude": [0.02, 0.01], "omega": [0.8, 1.3]},
    "simulation": {"t_final": 8}})");
}

TEST(Simulation, AgreesWithAnIndependentHighAccuracyIntegration) {
  // Dormand–Prince 5(4) at rtol 1e-8 against Fehlberg 7(8) at rtol 1e-12.
  SimulationRequest a = MakeSimulationRequest(Nonlinear());
  SimulationRequest b = a;
  b.integrator = ContinuousIntegrator::kRkf78;
  b.settings.rtol = 1e-12;
  b.settings.atol = 1e-14;
  const SimulationResult ra = Simulate(a), rb = Simulate(b);
  ASSERT_EQ(ra.status, SimulationResult::Status::kOk);
  ASSERT_EQ(rb.status, SimulationResult::Status::kOk);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(ra.ISE[i] / rb.ISE[i], 1.0, 2e-4);
    EXPECT_NEAR(ra.ISC[i] / rb.ISC[i], 1.0, 2e-4);
    EXPECT_NEAR(ra.max_abs_e1[i] / rb.max_abs_e1[i], 1.0, 2e-4);
  }
  EXPECT_NEAR(ra.tail_max_zeta_bar / rb.tail_max_zeta_bar, 1.0, 1e-3);
}

TEST(Simulation, SmallErrorsAreIntegratedAccurately) {
  // Telescope-scale errors (1e-6 rad): ISE must not be swamped by the absolute tolerance.
  // Reference: trapezoid over a finely recorded e1 of an rkf78 run at rtol 1e-12.
  Scenario s = Nonlinear();
  std::vector<AxisTrajectory> axes = s.trajectory.axes();
  for (AxisTrajectory& a : axes) a.amplitude *= 1e-3;
  s.trajectory = Trajectory(axes);
  s.disturbance.q->components[0].amplitude *= 1e-3;
  s.disturbance.friction->fc *= 1e-3;
  s.compensation.fc *= 1e-3;
  s.simulation.t_final = 4.0;
  const SimulationResult a = Simulate(MakeSimulationRequest(s));
  SimulationRequest b = MakeSimulationRequest(s);
  b.integrator = ContinuousIntegrator::kRkf78;
  b.settings.rtol = 1e-12;
  b.settings.atol = 1e-16;
  b.settings.output_rate = 20000.0;
  b.record = true;
  const SimulationResult rb = Simulate(b);
  ASSERT_EQ(a.status, SimulationResult::Status::kOk);
  ASSERT_EQ(rb.status, SimulationResult::Status::kOk);
  for (int i = 0; i < 2; ++i) {
    double trap = 0.0;
    for (std::size_t k = 1; k < rb.rows.size(); ++k) {
      const double e0 = rb.rows[k - 1][10 * i + 8], e1 = rb.rows[k][10 * i + 8];
      trap += 0.5 * (rb.times[k] - rb.times[k - 1]) * (e0 * e0 + e1 * e1);
    }
    EXPECT_LT(a.max_abs_e1[i], 1e-4);
    EXPECT_NEAR(a.ISE[i] / trap, 1.0, 1e-3) << i;
    EXPECT_NEAR(a.ISE[i] / rb.ISE[i], 1.0, 2e-4) << i;
  }
}

TEST(Simulation, ErrorShrinksAtTheIntegratorsOrder) {
  const Scenario s = Nonlinear();
  SimulationRequest ref = MakeSimulationRequest(s);
  ref.integrator = ContinuousIntegrator::kRkf78;
  ref.settings.rtol = 1e-12;
  ref.settings.atol = 1e-14;
  const double ise = Simulate(ref).ISE[0];
  double prev = 1e300;
  for (double tol : {1e-4, 1e-6, 1e-8}) {
    SimulationRequest r = MakeSimulationRequest(s);
    r.settings.rtol = tol;
    r.settings.atol = tol * 1e-2;
    const double err = std::abs(Simulate(r).ISE[0] / ise - 1.0);
    EXPECT_LT(err, prev) << tol;
    prev = err;
  }
  EXPECT_LT(prev, 1e-6);
  // Sampled mode: the plant's RK4 between samples converges at order 4 in the substep.
  SimulationRequest sm = MakeSimulationRequest(s);
  sm.settings.mode = SimulationSettings::Mode::kSampled;
  sm.settings.sample_rate = 500.0;
  sm.settings.t_final = 2.0;
  auto ise_at = [&](int substeps) {
    SimulationRequest r = sm;
    r.settings.substeps = substeps;
    return Simulate(r).ISE[0];
  };
  const double fine = ise_at(128);
  const double e1 = std::abs(ise_at(1) - fine), e2 = std::abs(ise_at(2) - fine);
  // 2⁴ = 16 for a fourth-order method; the pre-asymptotic ratio of this friction scenario
  // is 33.5 (error terms of orders 4 and 5 of the same sign).
  EXPECT_GT(e1 / e2, 8.0);
  EXPECT_LT(e1 / e2, 48.0);
}

// The sampled runner's two state layouts and two ways of evaluating xd at the RK4 stage
// times (one axis: a fixed-size state and the sine rotated from the sample's own xd, xd';
// otherwise a vector state and Trajectory::Position, once per distinct time) give the same
// run: axis 0 of a decoupled two-axis loop whose second axis moves rest-to-rest (which turns
// the rotation off) equals the one-axis run, its state bit for bit and its ISE to rounding.
TEST(Simulation, SampledStagePositionsMatchDirectEvaluation) {
  const std::string common = R"("gains": {"omega": 10, "kappa": 0.5},
      "simulation": {"mode": "sampled", "sample_rate": 1000, "substeps": 3, "t_final": 2},)";
  SimulationRequest one = MakeSimulationRequest(
      ParseScenario(R"({"plant": {"B": 2, "T": 0.01}, )" + common +
                    R"( "trajectory": {"type": "sine", "amplitude": 0.3, "omega": 2}})"));
  SimulationRequest two = MakeSimulationRequest(ParseScenario(
      R"({"plant": {"B": [[2, 0], [0, 1]], "T": [0.01, 0.02]}, )" + common +
      R"( "trajectory": {"type": "sine", "amplitude": [0.3, 0.2], "omega": [2, 3]}})"));
  AxisTrajectory sine, move;
  sine.amplitude = 0.3;
  sine.omega = 2.0;
  move.type = AxisTrajectory::Type::kRestToRest;
  move.from = 0.0;
  move.to = 0.4;
  move.start = 0.2;
  move.duration = 1.0;
  two.trajectory = Trajectory({sine, move});
  const SimulationResult a = Simulate(one), b = Simulate(two);
  ASSERT_EQ(a.status, SimulationResult::Status::kOk);
  ASSERT_EQ(b.status, SimulationResult::Status::kOk);
  EXPECT_EQ(a.max_abs_e1[0], b.max_abs_e1[0]);
  EXPECT_EQ(a.ISC[0], b.ISC[0]);
  EXPECT_NE(a.ISE[0], 0.0);
  EXPECT_NEAR(a.ISE[0] / b.ISE[0], 1.0, 1e-12);
}

TEST(Simulation, SampledConvergesToContinuous) {
  const Scenario s = Nonlinear();
  SimulationRequest c = MakeSimulationRequest(s);
  c.settings.t_final = 2.0;
  const SimulationResult rc = Simulate(c);
  double prev = 1e300;
  for (double rate : {1e3, 1e4, 1e5}) {
    SimulationRequest r = c;
    r.settings.mode = SimulationSettings::Mode::kSampled;
    r.settings.sample_rate = rate;
    const SimulationResult rs = Simulate(r);
    ASSERT_EQ(rs.status, SimulationResult::Status::kOk);
    const double err =
        std::abs(rs.ISE[0] / rc.ISE[0] - 1.0) + std::abs(rs.ISC[0] / rc.ISC[0] - 1.0);
    EXPECT_LT(err, prev) << rate;
    prev = err;
  }
  EXPECT_LT(prev, 2e-3);
  // Forward Euler at a high rate converges too.
  SimulationRequest e = c;
  e.settings.mode = SimulationSettings::Mode::kSampled;
  e.settings.sample_rate = 1e5;
  e.settings.observer = SimulationSettings::Discretization::kForwardEuler;
  EXPECT_NEAR(Simulate(e).ISE[0] / rc.ISE[0], 1.0, 1e-2);
}

TEST(Simulation, ConstantDisturbanceSteadyState) {
  // With w_c off a constant q leaves a steady-state error equal to the linear loop's
  // equilibrium −M⁻¹ b q (M from InterconnectionMatrix, b = q's entry in x2'); with
  // w_c = ẑ3 the error vanishes.
  for (bool wc : {false, true}) {
    Scenario s = ParseScenario(std::string(R"({"plant": {"B": 2, "T": 0.01},
        "gains": {"omega": 10, "kappa": 0.5}, "compensation": {"w_c": )") +
                               (wc ? "true" : "false") + R"(},
        "disturbance": {"q": {"type": "constant", "amplitude": 0.5}},
        "trajectory": {"type": "constant", "amplitude": 0}, "simulation": {"t_final": 30}})");
    const SimulationResult r = Simulate(MakeSimulationRequest(s));
    ASSERT_EQ(r.status, SimulationResult::Status::kOk);
    const MatrixXd M = InterconnectionMatrix(s.plant, s.physical(), s.compensation.w_c);
    VectorXd b = VectorXd::Zero(6);
    b[1] = 0.5;
    const VectorXd ss = -M.fullPivLu().solve(b);
    if (wc) {
      EXPECT_LT(r.tail_max_abs_e1[0], 1e-6);
      EXPECT_LT(std::abs(ss[0]), 1e-12);
    } else {
      EXPECT_GT(std::abs(ss[0]), 1e-2);
      EXPECT_NEAR(r.tail_max_abs_e1[0], std::abs(ss[0]), 1e-6 * std::abs(ss[0]) + 1e-9);
    }
  }
}

TEST(Simulation, NoiseIsSeededAndQuantizationMatters) {
  Scenario s = Nonlinear();
  s.simulation.mode = SimulationSettings::Mode::kSampled;
  s.simulation.t_final = 1.0;
  s.simulation.sample_rate = 2000.0;
  s.simulation.noise_std = 1e-5;
  const double a = Simulate(MakeSimulationRequest(s)).ISC[0];
  const double b = Simulate(MakeSimulationRequest(s)).ISC[0];
  s.simulation.seed = 2;
  const double c = Simulate(MakeSimulationRequest(s)).ISC[0];
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  s.simulation.noise_std = 0.0;
  const double clean = Simulate(MakeSimulationRequest(s)).ISE[0];
  s.simulation.encoder_bits = 32;
  const double q32 = Simulate(MakeSimulationRequest(s)).ISE[0];
  s.simulation.encoder_bits = 10;
  const double q10 = Simulate(MakeSimulationRequest(s)).ISE[0];
  EXPECT_LT(std::abs(q32 / clean - 1.0), 1e-4);
  EXPECT_GT(std::abs(q10 / clean - 1.0), std::abs(q32 / clean - 1.0));
  // The one-sample delay changes the loop.
  s.simulation.encoder_bits = 0;
  s.simulation.delay = true;
  EXPECT_NE(Simulate(MakeSimulationRequest(s)).ISE[0], clean);
}

TEST(Simulation, RecordsAtTheOutputRate) {
  Scenario s = Nonlinear();
  s.simulation.t_final = 1.0;
  s.simulation.output_rate = 50.0;
  SimulationRequest r = MakeSimulationRequest(s);
  r.record = true;
  const SimulationResult res = Simulate(r);
  ASSERT_EQ(res.times.size(), 51u);
  EXPECT_NEAR(res.times[10], 0.2, 1e-12);
  EXPECT_EQ(res.columns.size(), 20u);
  EXPECT_EQ(res.columns[0], "xd[0]");
  EXPECT_NEAR(res.rows[25][0], 0.02 * std::sin(0.8 * 0.5), 1e-15);  // xd at t = 0.5
  s.simulation.mode = SimulationSettings::Mode::kSampled;
  r = MakeSimulationRequest(s);
  r.record = true;
  EXPECT_EQ(Simulate(r).times.size(), 51u);
}

TEST(Simulation, SettingsValidation) {
  SimulationRequest r = MakeSimulationRequest(Nonlinear());
  r.settings.substeps = 0;
  EXPECT_THROW(Simulate(r), std::invalid_argument);
  r = MakeSimulationRequest(Nonlinear());
  r.settings.x1 = VectorXd::Zero(3);
  EXPECT_THROW(Simulate(r), std::invalid_argument);
  r = MakeSimulationRequest(Nonlinear());
  r.trajectory = Zero(1);
  EXPECT_THROW(Simulate(r), std::invalid_argument);
  EXPECT_TRUE(ValidateSimulationSettings(SimulationSettings{}, 1).empty());
  // Every declared rule of SimulationSettings::Serialize, and the two joint limits: the
  // message starts with the field and its value.
  const std::vector<std::pair<std::function<void(SimulationSettings&)>, std::string>> cases = {
      {[](SimulationSettings& x) { x.t_final = 0.0; },
       "simulation.t_final = 0: expected a number in [1e-06, 1000000] [s]"},
      {[](SimulationSettings& x) { x.t_final = std::nan(""); }, "simulation.t_final = nan"},
      {[](SimulationSettings& x) { x.rtol = 0.5; },
       "simulation.rtol = 0.5: expected a number in [1e-13, 0.1]"},
      {[](SimulationSettings& x) { x.atol = 0.0; }, "simulation.atol = 0"},
      {[](SimulationSettings& x) { x.sample_rate = -1.0; }, "simulation.sample_rate = -1"},
      {[](SimulationSettings& x) { x.encoder_bits = 63; },
       "simulation.encoder_bits = 63: expected an integer in [0, 62]"},
      {[](SimulationSettings& x) { x.noise_std = -1.0; }, "simulation.noise_std = -1"},
      {[](SimulationSettings& x) { x.substeps = 0; }, "simulation.substeps = 0"},
      {[](SimulationSettings& x) { x.output_rate = 0.0; }, "simulation.output_rate = 0"},
      {[](SimulationSettings& x) { x.divergence_threshold = 0.0; },
       "simulation.divergence_threshold = 0"},
      {[](SimulationSettings& x) { x.mode = static_cast<SimulationSettings::Mode>(7); },
       "simulation.mode = 7"},
      {[](SimulationSettings& x) { x.x1 = VectorXd::Zero(3); },
       "simulation.initial.x1: expected 1 entries"},
      {[](SimulationSettings& x) { x.z3 = VectorXd::Constant(1, INFINITY); },
       "simulation.initial.z3[0] = inf"},
      {[](SimulationSettings& x) { x.sample_rate = 1e9; },
       "simulation.sample_rate = 1000000000: expected a number in [0.001, 100000000] [Hz]"},
      {[](SimulationSettings& x) {
         x.mode = SimulationSettings::Mode::kSampled;
         x.sample_rate = 0.1;
       },
       "simulation.sample_rate = 0.1: expected at least 10 samples over t_final"},
      {[](SimulationSettings& x) { x.rtol = 1e-300; }, "simulation.rtol = 1e-300"},
      {[](SimulationSettings& x) { x.t_final = 1e9; }, "simulation.t_final = 1000000000"},
  };
  for (const auto& [set, expected] : cases) {
    SimulationSettings x;
    set(x);
    EXPECT_EQ(ValidateSimulationSettings(x, 1).rfind(expected, 0), 0u)
        << ValidateSimulationSettings(x, 1) << " / expected " << expected;
  }
}

TEST(Simulation, WorkLimits) {
  // The work of one run is bounded (model/valid_ranges.h), with the fields named: every
  // dimension counts — samples, substeps and axes; the stiffest rate, the tolerance and
  // the evaluation grid; the output's values per row.
  SimulationRequest r = MakeSimulationRequest(Nonlinear());
  EXPECT_EQ(SimulationWorkError(r), "");
  r.settings.mode = SimulationSettings::Mode::kSampled;
  r.settings.sample_rate = 5e7;
  EXPECT_EQ(SimulationWorkError(r).rfind("simulation.t_final, sample_rate, substeps = (8 s, "
                                         "50000000 Hz, 1) on 2 axes: expected t_final * "
                                         "sample_rate * substeps * axes <= 200000000 plant steps",
                                         0),
            0u)
      << SimulationWorkError(r);
  EXPECT_THROW(Simulate(r), std::invalid_argument);
  // A wall-clock budget bounds the time instead.
  r.control.max_seconds = 1.0;
  EXPECT_EQ(SimulationWorkError(r), "");
  r.control.max_seconds = std::numeric_limits<double>::infinity();
  r.settings.sample_rate = 1e4;
  r.settings.substeps = 1000;
  r.settings.t_final = 1000;
  EXPECT_NE(SimulationWorkError(r).find("plant steps"), std::string::npos);
  // The axes multiply the work: 1e6 samples at 100 substeps are fine on 2 axes, not on 32.
  r.settings.t_final = 100;
  r.settings.substeps = 100;
  EXPECT_EQ(SimulationWorkError(r), "");
  SimulationRequest wide = r;
  wide.plant.B = Eigen::MatrixXd::Identity(32, 32);
  wide.plant.T = Eigen::VectorXd::Constant(32, 0.002);
  EXPECT_NE(SimulationWorkError(wide).find("on 32 axes: expected"), std::string::npos)
      << SimulationWorkError(wide);
  // Continuous: 10 steps per stiffest time scale (1/T = 500 1/s here) × t_final.
  r = MakeSimulationRequest(Nonlinear());
  r.settings.t_final = 1e5;  // ≈ 10 × 1e5 × 500 × 2 axes = 1e9 > 1e8
  EXPECT_EQ(SimulationWorkError(r).rfind("simulation.t_final = 100000: the continuous run needs "
                                         "about 1e+09 integrator steps (500 1/s from the lag",
                                         0),
            0u)
      << SimulationWorkError(r);
  r.settings.t_final = 8e3;  // 8e7 steps
  EXPECT_EQ(SimulationWorkError(r), "");
  r.settings.rtol = 1e-12;  // 6.3× the steps
  EXPECT_NE(SimulationWorkError(r).find("rtol 1e-12"), std::string::npos) << SimulationWorkError(r);
  // A steep friction model is stiffness the integrator must follow (slope fc·ft).
  r = MakeSimulationRequest(Nonlinear());
  r.model.h = FrictionFunction(Eigen::VectorXd::Constant(1, 1e6), 1e6);
  EXPECT_NE(SimulationWorkError(r).find("1e+12 1/s from the friction slope fc*ft"),
            std::string::npos)
      << SimulationWorkError(r);
  // Rows kept in memory and streamed rows are bounded by their values; the output rate
  // alone counts only through the evaluation grid (2e7 points at 1e7 Hz over 2 s).
  r = MakeSimulationRequest(Nonlinear());
  r.settings.t_final = 2;
  r.settings.output_rate = 1e7;
  EXPECT_EQ(SimulationWorkError(r), "");
  r.record = true;
  EXPECT_EQ(SimulationWorkError(r).rfind(
                "simulation.t_final, output_rate = (2 s, 10000000 Hz) on 2 axes: expected "
                "t_final * output_rate * (1 + 10 axes) <= 20000000 output values kept in memory",
                0),
            0u)
      << SimulationWorkError(r);
  r.record = false;
  r.row_sink = [](double, const std::vector<double>&) {};
  EXPECT_EQ(SimulationWorkError(r).rfind("simulation.t_final, output_rate = (2 s, 10000000 Hz) "
                                         "on 2 axes: expected t_final * output_rate * (1 + 10 "
                                         "axes) <= 100000000 output values",
                                         0),
            0u)
      << SimulationWorkError(r);
}

// A long run's memory does not grow with simulated time when no rows are kept: the
// integrals accumulate point by point. The streamed Simpson sum equals the rule on the
// stored samples (a cubic is integrated exactly, on odd and even point counts).
TEST(Simulation, IntegralsNeedNoMemoryOfTheRun) {
  for (const int points : {2, 3, 4, 5, 10, 11}) {
    const double dt = 1.0 / (points - 1);
    double streamed = 0.0;
    {
      adrcert::internal::SimpsonSum sum;
      for (int k = 0; k < points; ++k) {
        const double t = k * dt;
        sum.Add(t * t * t);
      }
      streamed = sum.Value(dt);
    }
    // ∫₀¹ t³ dt = 1/4: exact for Simpson on an odd point count; the end correction is exact
    // on quadratics only (an even count: off by dt⁴/4 for t³, as the correction's error
    // term −dt⁴ f⁽³⁾/24 says); 2 points are the trapezoid, (0 + 1)/2.
    if (points == 2)
      EXPECT_DOUBLE_EQ(streamed, 0.5);
    else
      EXPECT_NEAR(streamed, 0.25, points % 2 == 1 ? 1e-15 : 1.000001 * std::pow(dt, 4) / 4) << points;
  }
}

// The output rate never changes the metrics: an output interval far beyond the run (it
// overflowed the step count: "ok, 0 steps" with max|e1| = 0) records t = 0 only.
TEST(Simulation, OutputRateDoesNotChangeTheMetrics) {
  SimulationRequest r = MakeSimulationRequest(Nonlinear());
  r.record = true;
  const SimulationResult a = Simulate(r);
  r.settings.output_rate = 1e-6;  // the smallest valid rate: one interval of 1e6 s
  const SimulationResult b = Simulate(r);
  ASSERT_EQ(b.status, SimulationResult::Status::kOk);
  EXPECT_GT(b.steps, 0);
  EXPECT_EQ(b.times.size(), 1u);
  EXPECT_NEAR(b.max_abs_e1[0], a.max_abs_e1[0], 1e-6 * a.max_abs_e1[0]);
  EXPECT_NEAR(b.ISE[0], a.ISE[0], 1e-4 * a.ISE[0]);
}

}  // namespace
}  // namespace adrcert
