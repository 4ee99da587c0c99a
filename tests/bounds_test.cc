#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/error_dynamics.h"
#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/lyapunov_bounds.h"
#include "adrcert/analysis/peak_bound.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/tune.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// A random certified scenario with an exogenous sine q(t) and a sine reference, run long
// enough (40 slowest time constants) for the tail to be the steady state.
std::optional<Scenario> RandomCertified(std::mt19937& rng, int n) {
  for (int attempt = 0; attempt < 50; ++attempt) {
    Scenario s = DefaultScenario();
    s.plant = testing::RandomPlant(rng, n);
    s.gains = testing::RandomScaledGains(rng, n);
    s.gains.kappa = testing::LogUniform(rng, 0.2, 1.0);
    s.gains.omega = testing::LogUniform(rng, 0.05, 0.5) / s.plant.T.maxCoeff();
    s.weights = IdentityWeights(n);
    s.compensation.fc = VectorXd::Zero(n);
    s.simulation = SimulationSettings{};
    for (VectorXd* v : {&s.simulation.x1, &s.simulation.x2, &s.simulation.u, &s.simulation.z1,
                        &s.simulation.z2, &s.simulation.z3})
      *v = VectorXd::Zero(n);
    std::vector<AxisTrajectory> axes(n);
    SineComponent q{VectorXd(n), VectorXd(n), VectorXd::Zero(n)};
    for (int i = 0; i < n; ++i) {
      axes[i].amplitude = testing::LogUniform(rng, 0.01, 1.0);
      axes[i].omega = testing::LogUniform(rng, 0.1, 1.0) * s.gains.kappa * s.gains.omega;
      q.amplitude[i] = testing::LogUniform(rng, 0.01, 1.0);
      q.omega[i] = testing::LogUniform(rng, 0.1, 3.0) * s.gains.kappa * s.gains.omega;
    }
    s.trajectory = Trajectory(axes);
    s.disturbance.q = DisturbanceSignal{{q}};
    if (CertificateSearcher(s.plant, s.gains).Exists(s.gains.omega) != Verdict::kProved)
      continue;
    const double alpha = SpectralAbscissa(ErrorDynamicsMatrix(s.plant, s.physical()));
    s.simulation.t_final = 40.0 / std::abs(alpha);
    return s;
  }
  return std::nullopt;
}

TEST(Bounds, PredictionsHoldOverRandomCertifiedScenarios) {
  // ≥ 200 certified scenarios: the simulated tail never exceeds any prediction; for n = 1
  // the Lyapunov e1 bound never beats the tight one (same input class); the bang-bang
  // input reaches ≥ 95 % of the tight bound.
  std::mt19937 rng(555);
  int checked = 0;
  for (int trial = 0; trial < 230; ++trial) {
    const int n = trial < 210 ? 1 : 2;
    const std::optional<Scenario> sc = RandomCertified(rng, n);
    if (!sc) continue;
    const Scenario& s = *sc;
    const CertifiedBounds cb = ComputeCertifiedBounds(s, /*tune_for_bound=*/n == 1);
    const PeakBound pb = ComputePeakBound(s.plant, s.gains, cb.inputs);
    const SimulationResult sim = Simulate(MakeSimulationRequest(s));
    ASSERT_EQ(sim.status, SimulationResult::Status::kOk) << trial;
    ASSERT_EQ(pb.status, PeakBound::Status::kExact) << trial << ": " << pb.note;
    ++checked;
    for (int i = 0; i < n; ++i) {
      EXPECT_GE(pb.peak_e1[i] * (1 + 1e-6), sim.tail_max_abs_e1[i]) << "trial " << trial;
      if (cb.ultimate_e1) {
        EXPECT_GE((*cb.ultimate_e1)[i], sim.tail_max_abs_e1[i]) << "trial " << trial;
        if (n == 1) {
          EXPECT_GE((*cb.ultimate_e1)[i], pb.peak_e1[i] * (1 - 1e-6)) << "trial " << trial;
        }
      }
    }
    if (cb.ultimate_zeta) {
      EXPECT_GE(*cb.ultimate_zeta, sim.tail_max_zeta_bar) << "trial " << trial;
    }
    if (trial % 20 == 0) {
      VectorXd wbar(2 * n);
      wbar << cb.inputs.xd3, cb.inputs.z3rate;
      for (int i = 0; i < n; ++i)
        EXPECT_GE(WorstCasePeak(s.plant, s.physical(), pb.l1, wbar, i), 0.95 * pb.peak_e1[i])
            << trial;
    }
  }
  EXPECT_GE(checked, 200);
}

TEST(Bounds, OnlyTheReferenceTermRemainsWithZeroDerivativeBounds) {
  // docs/theory.md §8: with every derivative bound 0 except x_b3, a = 0 and Γ_V = γ‖B⁻¹‖x_b3.
  Scenario s = ParseScenario(R"({"plant": {"B": [[2, 0.3], [0.1, 0.5]], "T": [0.01, 0.02]},
      "gains": {"omega": 5, "kappa": 0.5}, "bounds": {"qt": 0},
      "trajectory": {"type": "sine", "amplitude": [0.3, 0.2], "omega": [2, 3]}})");
  const BoundInputs in = DeriveBoundInputs(s);
  EXPECT_EQ(in.source, "scenario");
  EXPECT_TRUE(in.exogenous);
  const OptimizedCertificate oc = SearchCertificate(s.plant, s.gains);
  ASSERT_TRUE(oc.certified());
  for (double gamma : {1.0, 2.5}) {
    const LyapunovBounds b = ComputeLyapunovBounds(s.plant, s.gains, oc.Pc, oc.Po, gamma, in);
    EXPECT_EQ(b.a, 0.0);
    const double binv = Eigen::JacobiSVD<MatrixXd>(s.plant.B.inverse()).singularValues()(0);
    const double xb3 = std::hypot(0.3 * 8.0, 0.2 * 27.0);  // ‖(a_i ω_i³)‖₂
    EXPECT_NEAR(b.Gamma_V, gamma * binv * xb3, 1e-12 * b.Gamma_V);
  }
}

TEST(Bounds, ModelDerivedInputs) {
  // Friction fc·tanh(ft·x2): ∂/∂x2 ≤ fc·ft; a reference h_u with the same ft leaves
  // |fc_plant − fc_model|·ft in q; a sine q gives qt = ‖a ω‖.
  const Scenario s =
      ParseScenario(R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 5, "kappa": 0.5},
      "disturbance": {"friction": {"fc": 0.5, "ft": 1000}, "q": {"type": "sine", "amplitude": 0.2, "omega": 3}},
      "compensation": {"h_u": "reference", "fc": 0.4}})");
  const BoundInputs in = DeriveBoundInputs(s);
  EXPECT_EQ(in.source, "models");
  EXPECT_NEAR(in.d.h2b, 400.0, 1e-12);
  EXPECT_NEAR(in.d.qz2, 100.0, 1e-9);
  EXPECT_NEAR(in.d.qt, 0.6, 1e-15);
  EXPECT_FALSE(in.exogenous);
  EXPECT_NEAR(in.xb3, 1000.0, 1e-9);  // sin(10 t) default: 10³
}

TEST(Bounds, ImpulseL1AgainstMatrixExponentialQuadrature) {
  // Independent L1 norm: y(t) = e^{At}G on a fine uniform grid by repeated multiplication
  // with e^{A h}, trapezoid of |y| (reference accurate to ~1e-5 here).
  const Plant plant = MakePlant(MatrixXd::Constant(1, 1, 2.0), VectorXd::Constant(1, 0.05));
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 4.0, 0.5));
  const ImpulseL1 l1 = ComputeImpulseL1(plant, g);
  ASSERT_TRUE(l1.stable);
  const MatrixXd A = ErrorDynamicsMatrix(plant, g);
  const MatrixXd G = PeakInputMatrix(plant);
  const double h = 2e-4, T = l1.horizon;
  const MatrixXd E = (A * h).exp();
  MatrixXd X = G;
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(2), prev = X.row(0).cwiseAbs().transpose();
  for (double t = h; t <= T; t += h) {
    X = E * X;
    const VectorXd cur = X.row(0).cwiseAbs().transpose();
    acc += 0.5 * h * (prev + cur);
    prev = cur;
  }
  for (int j = 0; j < 2; ++j) EXPECT_NEAR(l1.norms(0, j) / acc[j], 1.0, 1e-4) << j;
}

TEST(Bounds, StateDependentTermsUseSmallGain) {
  // A small estimate-based h_u: the peak bound closes by small gain and still holds.
  Scenario s = ParseScenario(R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 10, "kappa": 0.5},
      "compensation": {"h_u": "estimate", "fc": 0.001, "ft": 1},
      "disturbance": {"friction": {"fc": 0.001, "ft": 1}},
      "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}, "simulation": {"t_final": 40}})");
  const CertifiedBounds cb = ComputeCertifiedBounds(s, false);
  const PeakBound pb = ComputePeakBound(s.plant, s.gains, cb.inputs);
  ASSERT_EQ(pb.status, PeakBound::Status::kSmallGain) << pb.note;
  EXPECT_LT(pb.loop_gain, 1.0);
  const SimulationResult r = Simulate(MakeSimulationRequest(s));
  EXPECT_GE(pb.peak_e1[0], r.tail_max_abs_e1[0]);
  // A large one does not close.
  s.compensation.fc[0] = 50.0;
  s.compensation.ft = 100.0;
  const PeakBound big = ComputePeakBound(s.plant, s.gains, DeriveBoundInputs(s));
  EXPECT_EQ(big.status, PeakBound::Status::kNotApplicable);
}

TEST(Bounds, TuneImprovesOnTheStart) {
  Scenario s = ParseScenario(R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 5, "kappa": 0.5},
      "disturbance": {"q": {"type": "sine", "amplitude": 0.5, "omega": 2}},
      "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}})");
  const TuneSummary t = Tune(s);
  ASSERT_TRUE(t.found);
  ASSERT_GT(t.start_bound, 0.0);
  EXPECT_LE(t.bound, t.start_bound);
  // The reported optimum is certified and its bound recomputes.
  s.gains.omega = t.omega;
  s.gains.kappa = t.kappa;
  EXPECT_TRUE(SearchCertificate(s.plant, s.gains).certified());
  EXPECT_NEAR(ComputePeakBound(s.plant, s.gains, DeriveBoundInputs(s)).peak_e1.maxCoeff() / t.bound,
              1.0, 1e-9);
}

}  // namespace
}  // namespace adrcert

namespace adrcert {
namespace {

// The stiff path of the L1 norms (exact exponential steps) against Dormand–Prince on a loop
// where both are affordable (fastest/slowest decay ≈ 1e4), and on a stiff loop (T = 1e-5 s,
// ω = 0.3: ratio ≈ 1e7) where only the exponential path reaches its horizon.
TEST(PeakBound, ExponentialL1AgreesWithDopri5AndHandlesStiffLoops) {
  const Plant plant = MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 1e-3));
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 1.0, 0.1));
  const ImpulseL1 a = ComputeImpulseL1(plant, g, L1Method::kDopri5);
  const ImpulseL1 b = ComputeImpulseL1(plant, g, L1Method::kExponential);
  ASSERT_TRUE(a.converged && b.converged);
  EXPECT_EQ(b.method, "exponential");
  for (int k = 0; k < a.norms.rows(); ++k)
    for (int j = 0; j < a.norms.cols(); ++j)
      EXPECT_NEAR(b.norms(k, j), a.norms(k, j), 1e-5 * a.norms.col(j).maxCoeff()) << k << j;
  const Plant stiff = MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 1e-5));
  const ImpulseL1 c = ComputeImpulseL1(stiff, ToPhysical(BandwidthGains(1, 0.3, 0.1)));
  EXPECT_TRUE(c.converged);
  EXPECT_EQ(c.method, "exponential");
  EXPECT_LT(c.steps, 100000);
}

}  // namespace
}  // namespace adrcert

namespace adrcert {
namespace {

// A Lyapunov bound needs a λ_min(Q_Y1) proved positive: for the paper plant at ω = 0.1
// (T = 0.1 s) the double estimate is ~1e-17 of ‖Q_Y1‖, i.e. round-off, and no bound is
// reported (it used to be Λ_V ≈ 2e-15 and ultimate bounds of 1e24).
TEST(Bounds, NoLyapunovBoundFromRoundOff) {
  const Scenario s = LoadScenarioFile(std::string(ADRCERT_SOURCE_DIR) +
                                      "/notebooks-data/scenarios/paper_sim/T0.1_w0.1_wcon.json");
  const CertifiedBounds cb = ComputeCertifiedBounds(s, /*tune_for_bound=*/true);
  ASSERT_TRUE(cb.certificate.certified());
  EXPECT_FALSE(cb.margin_bounds.valid);
  EXPECT_FALSE(cb.tuned.found);
  EXPECT_FALSE(cb.ultimate_e1.has_value());
  EXPECT_FALSE(cb.ultimate_zeta.has_value());
}

// Outside its theory (w_c off) the derivative route is not applicable, with the reason;
// the value route of docs/theory.md §12 covers it and is sound against the simulation.
TEST(Bounds, TightBoundNotApplicableWithCompensationOff) {
  Scenario s = DefaultScenario();
  s.compensation.w_c = DisturbanceCompensation::kOff;
  s.simulation.t_final = 2.0;
  const CrosscheckSummary r = Crosscheck(s);
  EXPECT_EQ(r.derivative_peak.status, PeakBound::Status::kNotApplicable);
  EXPECT_NE(r.derivative_peak.note.find("w_c = z3 and B_model = B"), std::string::npos)
      << r.derivative_peak.note;
  if (r.value.stable) {
    EXPECT_EQ(r.peak.status, PeakBound::Status::kValueBounded);
    EXPECT_EQ(r.peak.routes.front(), "value");
  }
  Plant p = DefaultScenario().plant;
  p.B_model(0, 0) = 1.5;
  const PeakBound pb = ComputePeakBound(p, DefaultScenario().gains, BoundInputs{});
  EXPECT_EQ(pb.status, PeakBound::Status::kNotApplicable);
  EXPECT_NE(pb.note.find("B_model = B"), std::string::npos) << pb.note;
}

}  // namespace
}  // namespace adrcert
