// The value-bounded tight bounds of docs/theory.md §12: the exogenous-input loop against the
// closed loop of §3, its L1 norms against an independent quadrature, the worst-case input,
// the invariant ellipsoid against the L1 bound, and soundness against the simulator over
// random friction scenarios.
#include "adrcert/analysis/value_bound.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/interconnection.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"
#include "friction_scenarios.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Sorted eigenvalues (real part, then imaginary).
std::vector<std::complex<double>> Sorted(const MatrixXd& A) {
  const Eigen::VectorXcd ev = Eigenvalues(A);
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(), [](auto a, auto b) {
    return a.real() != b.real() ? a.real() < b.real() : a.imag() < b.imag();
  });
  return v;
}

// The vertical telescope axis of docs/theory.md §9 alone: B = 1/30, Table 2 gains, T = 0.5 ms.
Plant VerticalPlant() {
  return MakePlant(MatrixXd::Constant(1, 1, 1.0 / 30.0), VectorXd::Constant(1, 5e-4));
}
PhysicalGains VerticalGains() {
  PhysicalGains g;
  g.Kp = VectorXd::Constant(1, 225);
  g.Kd = VectorXd::Constant(1, 24);
  g.K1 = VectorXd::Constant(1, 240);
  g.K2 = VectorXd::Constant(1, 22800);
  g.K3 = VectorXd::Constant(1, 0.8e6);
  return g;
}

// ξ = [e1 e2 ε1 ε2 ẑ3 u] is an affine change of the coordinates of docs/theory.md §3: the same
// spectrum for w_c on and off, B_model = B and ≠ B, coupled axes.
TEST(ExogenousLoop, SpectrumMatchesTheInterconnection) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 1 + trial % 2;
    Plant p = testing::RandomPlant(rng, n);
    if (trial % 3 == 0) p.B_model = p.B * testing::LogUniform(rng, 0.5, 2.0);
    const PhysicalGains g = ToPhysical(testing::RandomScaledGains(rng, n));
    for (DisturbanceCompensation wc :
         {DisturbanceCompensation::kObserver, DisturbanceCompensation::kOff}) {
      const auto a = Sorted(MakeExogenousLoop(p, g, wc).A);
      const auto b = Sorted(InterconnectionMatrix(p, g, wc));
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_LT(std::abs(a[k] - b[k]), 1e-6 * (1.0 + std::abs(b[k]))) << trial << " " << k;
    }
  }
}

// ∫|c e^{At} g| dt by exact e^{Ah} steps on a uniform grid (h = 0.02/max|λ|) and the
// composite Simpson rule up to 40/|α|: independent of the library's integrators.
double QuadratureL1(const MatrixXd& A, const VectorXd& g, int row) {
  const Eigen::VectorXcd ev = Eigenvalues(A);
  double rho = 0.0;
  for (Eigen::Index k = 0; k < ev.size(); ++k) rho = std::max(rho, std::abs(ev[k]));
  const double alpha = SpectralAbscissa(A);
  const double h = 0.02 / rho, t_end = 40.0 / std::abs(alpha);
  const MatrixXd E = (A * h).exp();
  VectorXd x = g;
  double sum = 0.0;
  long steps = static_cast<long>(t_end / h);
  steps += steps % 2;
  std::vector<double> f;
  f.reserve(static_cast<std::size_t>(steps) + 1);
  for (long k = 0; k <= steps; ++k) {
    f.push_back(std::abs(x[row]));
    x = E * x;
  }
  for (long k = 0; k < steps; k += 2) sum += h / 3.0 * (f[k] + 4 * f[k + 1] + f[k + 2]);
  return sum;
}

TEST(ValueBound, L1NormsMatchAnIndependentQuadrature) {
  const ExogenousLoop L =
      MakeExogenousLoop(VerticalPlant(), VerticalGains(), DisturbanceCompensation::kObserver);
  const ImpulseL1 l1 = ComputeImpulseL1(L.A, L.G, 1);
  ASSERT_TRUE(l1.stable && l1.converged);
  for (int j = 0; j < 3; ++j) {
    const double q = QuadratureL1(L.A, L.G.col(j), 0);
    EXPECT_NEAR(l1.norms(0, j), q, 1e-4 * q) << "channel " << j;
  }
  // docs/theory.md §12 reference figure: ‖g_{e1←h}‖₁ = 2.02e-3 (vertical axis, T = 0.5 ms).
  EXPECT_NEAR(l1.norms(0, 1), 2.02e-3, 0.005e-3);
}

// Trial 0: the vertical telescope axis; then random one-axis plants with bandwidth gains.
ExogenousLoop TrialLoop(std::mt19937& rng, int trial) {
  if (trial == 0)
    return MakeExogenousLoop(VerticalPlant(), VerticalGains(), DisturbanceCompensation::kObserver);
  const Plant p = testing::RandomPlant(rng, 1);
  const PhysicalGains g =
      ToPhysical(BandwidthGains(1, testing::LogUniform(rng, 0.05, 0.3) / p.T[0], 0.5));
  return MakeExogenousLoop(p, g, DisturbanceCompensation::kObserver);
}

// The bang-bang input sign(g(T − t)) of each channel attains its share of the bound.
TEST(ValueBound, WorstCaseInputAttainsEachChannelsShare) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 6; ++trial) {
    const ExogenousLoop L = TrialLoop(rng, trial);
    const ImpulseL1 l1 = ComputeImpulseL1(L.A, L.G, 1);
    ASSERT_TRUE(l1.stable && l1.converged) << trial;
    for (int j = 0; j < 3; ++j) {
      VectorXd w = VectorXd::Zero(3);
      w[j] = 1.0;
      const double attained = std::abs(WorstCasePeak(L.A, L.G, l1, w, 0));
      EXPECT_GE(attained, 0.95 * l1.norms(0, j)) << trial << " channel " << j;
      EXPECT_LE(attained, 1.0001 * l1.norms(0, j)) << trial << " channel " << j;
    }
  }
}

// For one vertex (a time-invariant loop) the invariant ellipsoid bounds the worst-case
// peak, which the L1 norm attains: the ellipsoid can never be below the L1 bound.
TEST(ValueBound, EllipsoidIsNeverBelowTheL1BoundForOneVertex) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 8; ++trial) {
    const ExogenousLoop L = TrialLoop(rng, trial);
    const ImpulseL1 l1 = ComputeImpulseL1(L.A, L.G, 1);
    const VectorXd w = (VectorXd(3) << 0.3, 1.0, 0.5).finished();
    const EllipsoidBound e = EllipsoidPeakBound({L.A}, L.G, w, MatrixXd::Identity(1, 6));
    ASSERT_EQ(e.status, EllipsoidBound::Status::kVerified) << trial << ": " << e.note;
    EXPECT_GE(e.peak_e1[0], 0.999 * l1.norms.row(0).dot(w)) << trial;
  }
}

// Friction opposes motion (docs/theory.md §9): h(x2) = −fc·tanh(ft·x2); "paper_sign" flips it.
TEST(ValueBound, FrictionOpposesMotionUnlessThePaperSignIsAsked) {
  const std::string base = R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 5, "kappa": 0.5,
      "observer": [3, 3, 1], "controller": [1, 2]}, "compensation": {"h_u": "reference"},
      "disturbance": {"friction": {"fc": 0.5, "ft": 100)";
  for (bool paper : {false, true}) {
    const Scenario s = ParseScenario(base + (paper ? R"(, "paper_sign": true}}})" : "}}}"));
    const LoopModel m = MakeLoopModel(s);
    const double x2 = 0.1, zero = 0.0;
    double h = 0.0, hu = 0.0;
    m.h.value(&zero, &x2, &h);
    m.h2.value(&zero, &x2, &hu);
    const double expect = (paper ? 1.0 : -1.0) * 0.5 * std::tanh(10.0);
    EXPECT_DOUBLE_EQ(h, expect);
    EXPECT_DOUBLE_EQ(hu, expect);  // the compensation mirrors the plant
  }
  EXPECT_THROW(ParseScenario(base + R"(, "paper_sign": 1}}})"), std::invalid_argument);
}

// Soundness: random friction scenarios (random fc, ft up to 1e3, slow and fast sine
// references, coupled B, every h_u design, a sine q) simulated with the simulator; the
// simulated tail never exceeds the reported tight bound, whichever route gave it.
TEST(ValueBound, SoundOverRandomFrictionScenarios) {
  std::mt19937 rng(2026);
  int checked = 0, split_used = 0, value_used = 0;
  for (int trial = 0; checked < 100 && trial < 400; ++trial) {
    std::optional<Scenario> drawn = testing::RandomFrictionScenario(rng, trial);
    if (!drawn) continue;
    Scenario& s = *drawn;
    const int n = s.n();
    const CrosscheckSummary r = Crosscheck(s);
    if (r.simulated.status != SimulationResult::Status::kOk || r.transient_factor > 1e-3) continue;
    if (r.peak.status == PeakBound::Status::kNotApplicable) continue;
    ++checked;
    for (const std::string& route : r.peak.routes) {
      split_used += route == "delta_split";
      value_used += route == "value";
    }
    for (int i = 0; i < n; ++i)
      EXPECT_GE(r.peak.peak_e1[i], r.simulated.tail_max_abs_e1[i])
          << "trial " << trial << " axis " << i << " route " << r.peak.routes[i];
    if (r.value.split.status == EllipsoidBound::Status::kVerified) {
      for (int i = 0; i < n; ++i)
        EXPECT_GE(r.value.split.peak_e1[i], r.simulated.tail_max_abs_e1[i])
            << "split, trial " << trial;
    }
  }
  EXPECT_GE(checked, 100);
  EXPECT_GT(value_used, 0);
  EXPECT_GT(split_used, 0);
}

}  // namespace
}  // namespace adrcert
