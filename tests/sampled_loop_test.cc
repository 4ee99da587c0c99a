// The sampled-data loop of docs/theory.md §10 (analysis/sampled_loop.h): the Stein solver, the
// verified Schur decision, A_d against an independent construction, the h → 0 limit, and
// agreement with the simulator's sampled mode sample by sample.

#include "adrcert/analysis/sampled_loop.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/numerics/interval_search.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"
#include "adrcert/simulation/simulation.h"
#include "test_util.h"

namespace adrcert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double Radius(const MatrixXd& A) { return A.eigenvalues().cwiseAbs().maxCoeff(); }

TEST(SteinEquation, SolvesAndMatchesTheKroneckerSolution) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int N = 2 + trial % 7;
    MatrixXd A = MatrixXd::Random(N, N);
    A *= (0.2 + 0.75 * testing::Uniform(rng, 0.0, 1.0)) / Radius(A);
    const MatrixXd Q = testing::RandomSpd(rng, N);
    const LyapunovSolution s = SolveDiscreteLyapunov(A, Q);
    EXPECT_LT(s.relative_residual, 1e-12) << N;
    // vec(AᵀPA) − vec(P) = (Aᵀ⊗Aᵀ − I) vec(P) = −vec(Q).
    MatrixXd K = MatrixXd::Zero(N * N, N * N);
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) K.block(j * N, i * N, N, N) = A(i, j) * A.transpose();
    K -= MatrixXd::Identity(N * N, N * N);
    const VectorXd q = Eigen::Map<const VectorXd>(Q.data(), N * N);
    const VectorXd p = K.partialPivLu().solve(-q);
    EXPECT_LT((Eigen::Map<const VectorXd>(s.P.data(), N * N) - p).norm(), 1e-10 * p.norm());
  }
  EXPECT_THROW(SolveDiscreteLyapunov(-MatrixXd::Identity(2, 2), MatrixXd::Identity(2, 2)),
               std::invalid_argument);  // eigenvalue −1: no Cayley transform
}

TEST(VerifySchur, ProvesInsideAndOutsideAndNotOnTheCircle) {
  using D = HurwitzVerdict::Decision;
  MatrixXd A(2, 2);
  A << 0.5, 3.0, 0.0, -0.99;
  EXPECT_EQ(VerifySchur(A).decision, D::kStable);
  A(1, 1) = -1.01;
  EXPECT_EQ(VerifySchur(A).decision, D::kUnstable);
  const double t = 0.3;
  MatrixXd R(2, 2);  // a rotation: |λ| = 1 exactly
  R << std::cos(t), -std::sin(t), std::sin(t), std::cos(t);
  EXPECT_EQ(VerifySchur(R).decision, D::kUndecided);
  // A random campaign against the eigenvalue moduli, away from the circle.
  std::mt19937 rng(11);
  int decided = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int N = 2 + trial % 10;
    MatrixXd M = MatrixXd::Random(N, N);
    const double rho = testing::LogUniform(rng, 0.3, 3.0);
    M *= rho / Radius(M);
    const double r = Radius(M);
    const HurwitzVerdict v = VerifySchur(M);
    if (std::abs(r - 1.0) > 1e-6) {
      if (v.decision != D::kUndecided) ++decided;
      if (v.stable()) {
        EXPECT_LT(r, 1.0);
      }
      if (v.unstable()) {
        EXPECT_GT(r, 1.0);
      }
    }
  }
  EXPECT_GT(decided, 280);
}

// The loop of Section 3's paper plant (B = 1, T = 0.1, κ = 0.01) at ω, and a coupled
// two-axis plant with B_model ≠ B.
Plant CoupledPlant() {
  MatrixXd B(2, 2);
  B << 0.2, 0.03, 0.01, 0.0333;
  Plant p = MakePlant(B, Eigen::Vector2d(0.002, 0.003));
  p.B_model = 1.1 * B;
  return p;
}

// Independent A_d for the zero-order-hold observer: the whole loop over one period as one
// continuous system with y and the applied input held, s = [x (3n); ẑ (3n); y (n); a (n)],
// integrated by one matrix exponential; a = F ẑ or v_prev assembled entry by entry.
MatrixXd AugmentedAd(const Plant& plant, const PhysicalGains& g, DisturbanceCompensation wc,
                     double h, bool delay) {
  const int n = plant.n(), S = 8 * n;
  MatrixXd M = MatrixXd::Zero(S, S);
  for (int i = 0; i < n; ++i) {
    M(i, n + i) = 1.0;                                                // x1' = x2
    for (int j = 0; j < n; ++j) M(n + i, 2 * n + j) = plant.B(i, j);  // x2' = B u
    M(2 * n + i, 2 * n + i) = -1.0 / plant.T[i];                      // u' = (a − u)/T
    M(2 * n + i, 7 * n + i) = 1.0 / plant.T[i];
    // ẑ1' = −K1 ẑ1 + ẑ2 + K1 y;  ẑ2' = −K2 ẑ1 + ẑ3 + K2 y + (B0 a)_i;  ẑ3' = −K3 ẑ1 + K3 y.
    const int z1 = 3 * n + i, z2 = 4 * n + i, z3 = 5 * n + i, y = 6 * n + i;
    M(z1, z1) = -g.K1[i];
    M(z1, z2) = 1.0;
    M(z1, y) = g.K1[i];
    M(z2, z1) = -g.K2[i];
    M(z2, z3) = 1.0;
    M(z2, y) = g.K2[i];
    for (int j = 0; j < n; ++j) M(z2, 7 * n + j) = plant.B_model(i, j);
    M(z3, z1) = -g.K3[i];
    M(z3, y) = g.K3[i];
  }
  const MatrixXd E = (M * h).exp();
  const double c = wc == DisturbanceCompensation::kObserver ? 1.0 : 0.0;
  MatrixXd K = MatrixXd::Zero(n, 3 * n);
  for (int i = 0; i < n; ++i) {
    K(i, i) = -g.Kp[i];
    K(i, n + i) = -g.Kd[i];
    K(i, 2 * n + i) = -c;
  }
  const MatrixXd F = plant.B_model.inverse() * K;
  const int N = delay ? 7 * n : 6 * n;
  MatrixXd In = MatrixXd::Zero(S, N);  // ξ → s(0)
  In.topLeftCorner(6 * n, 6 * n).setIdentity();
  In.block(6 * n, 0, n, n).setIdentity();  // y = x1
  if (delay)
    In.block(7 * n, 6 * n, n, n).setIdentity();
  else
    In.block(7 * n, 3 * n, n, 3 * n) = F;
  MatrixXd Ad = MatrixXd::Zero(N, N);
  Ad.topRows(6 * n) = (E * In).topRows(6 * n);
  if (delay) Ad.block(6 * n, 3 * n, n, 3 * n) = F;
  return Ad;
}

TEST(SampledLoop, MatrixAgreesWithTheAugmentedExponential) {
  const ScaledGains sg = BandwidthGains(2, 60.0, 0.2);
  const PhysicalGains g = ToPhysical(sg);
  for (const bool delay : {false, true})
    for (const auto wc : {DisturbanceCompensation::kObserver, DisturbanceCompensation::kOff})
      for (const double h : {1e-4, 1e-3, 5e-3}) {
        const Plant p = CoupledPlant();
        SampledLoop loop{h, ObserverDiscretization::kZeroOrderHold, delay};
        const MatrixXd a = SampledLoopMatrix(p, g, wc, loop);
        const MatrixXd b = AugmentedAd(p, g, wc, h, delay);
        EXPECT_LT((a - b).norm(), 1e-10 * b.norm()) << h << " " << delay;
        EXPECT_NEAR(Radius(a), Radius(b), 1e-10);
      }
}

// The largest stable ω of the sampled loop by bisection on the proved verdicts (the first
// stability change above ω = 1).
double SampledOmegaMax(const Plant& p, double h, ObserverDiscretization obs, bool delay) {
  auto stable = [&](double w) {
    const PhysicalGains g = ToPhysical(BandwidthGains(1, w, 0.1));
    return AnalyzeSampledStability(p, g, DisturbanceCompensation::kObserver,
                                   SampledLoop{h, obs, delay})
        .stable();
  };
  double lo = 1.0, hi = 1.0;
  EXPECT_TRUE(stable(lo));
  while (stable(hi)) hi *= 1.25;
  for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(SampledLoop, OmegaMaxTendsToTheContinuousOneAsTheSamplePeriodShrinks) {
  // Paper plant B = 1, T = 0.1 s, κ = 0.1: continuous ω_max = 36.2656436 rad/s (bandwidth,
  // docs/theory.md §3). Over three rates the sampled ω_max approaches it monotonically, from
  // below for this κ, with or without the delay (not in general: for κ = 0.01 near ωh ≈ 0.5
  // the sampled loop is stable beyond the continuous ω_max; see sampled_loop.ipynb).
  const Plant p = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const double continuous = 36.2656436;
  for (const bool delay : {false, true}) {
    double last = 0.0;
    for (const double h : {1e-2, 1e-3, 1e-4}) {
      const double w = SampledOmegaMax(p, h, ObserverDiscretization::kZeroOrderHold, delay);
      EXPECT_LT(w, continuous * (1 + 1e-6)) << h;
      EXPECT_GT(w, last) << h;
      last = w;
    }
    EXPECT_NEAR(last, continuous, 0.01 * continuous) << delay;
  }
}

TEST(SampledLoop, EulerObserverLosesStabilityWhereZohDoesNot) {
  // Paper plant, κ = 0.1, ω = 1 rad/s sampled at ωh = 1: the exact hold keeps the loop
  // stable (ρ(A_d) ≈ 0.963) while forward Euler's observer pushes it out (ρ ≈ 1.049); at
  // ωh = 0.5 both are stable.
  const Plant p = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 1.0, 0.1));
  auto verdict = [&](double h, ObserverDiscretization o) {
    return AnalyzeSampledStability(p, g, DisturbanceCompensation::kObserver,
                                   SampledLoop{h, o, false})
        .verdict;
  };
  using D = HurwitzVerdict::Decision;
  EXPECT_EQ(verdict(1.0, ObserverDiscretization::kZeroOrderHold), D::kStable);
  EXPECT_EQ(verdict(1.0, ObserverDiscretization::kForwardEuler), D::kUnstable);
  EXPECT_EQ(verdict(0.5, ObserverDiscretization::kZeroOrderHold), D::kStable);
  EXPECT_EQ(verdict(0.5, ObserverDiscretization::kForwardEuler), D::kStable);
}

TEST(SampledLoop, SimulatorRunsTheSameMapSampleBySample) {
  // The simulator's sampled mode (xd = 0, no disturbances, many RK4 substeps) against
  // ξ_k = A_d^k ξ_0, for the coupled plant with and without the delay and both observers.
  const ScaledGains sg = BandwidthGains(2, 60.0, 0.2);
  for (const bool delay : {false, true})
    for (const auto obs :
         {ObserverDiscretization::kZeroOrderHold, ObserverDiscretization::kForwardEuler}) {
      SimulationRequest r;
      r.plant = CoupledPlant();
      r.gains = sg;
      std::vector<AxisTrajectory> axes(2);
      for (AxisTrajectory& a : axes) {
        a.type = AxisTrajectory::Type::kConstant;
        a.amplitude = 0.0;
      }
      r.trajectory = Trajectory(axes);
      SimulationSettings& s = r.settings;
      s.mode = SimulationSettings::Mode::kSampled;
      s.sample_rate = 2000.0;
      s.t_final = 0.05;
      s.output_rate = 2000.0;
      s.substeps = 200;
      s.observer = obs;
      s.delay = delay;
      s.x1 = Eigen::Vector2d(0.01, -0.02);
      s.x2 = s.u = s.z1 = s.z2 = s.z3 = VectorXd::Zero(2);
      s.z2 = Eigen::Vector2d(0.1, 0.0);
      r.record = true;
      const SimulationResult sim = Simulate(r);
      ASSERT_EQ(sim.status, SimulationResult::Status::kOk);
      const MatrixXd Ad = SampledLoopMatrix(r.plant, ToPhysical(sg), r.w_c,
                                            SampledLoop{1.0 / s.sample_rate, obs, delay});
      VectorXd xi = VectorXd::Zero(Ad.rows());
      xi.segment(0, 2) = s.x1;
      xi.segment(8, 2) = s.z2;
      double worst = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < sim.rows.size(); ++k) {
        // Row columns per axis: xd, x1, x2, u, v, z1, z2, z3, e1, e2.
        for (int i = 0; i < 2; ++i) {
          const double* row = &sim.rows[k][10 * i];
          const double ref[6] = {xi[i], xi[2 + i], xi[4 + i], xi[6 + i], xi[8 + i], xi[10 + i]};
          const double got[6] = {row[1], row[2], row[3], row[5], row[6], row[7]};
          for (int c = 0; c < 6; ++c) {
            worst = std::max(worst, std::abs(ref[c] - got[c]));
            scale = std::max(scale, std::abs(ref[c]));
          }
        }
        xi = Ad * xi;
      }
      EXPECT_LT(worst, 1e-8 * scale) << "delay " << delay << " observer " << static_cast<int>(obs);
    }
}

// The simulator's sampled mode (full loop with a sine reference) stays bounded just below
// the computed sampled ω_max and diverges just above it.
void ExpectSimulatorBracketsOmegaMax(const Plant& plant, double kappa, double rate,
                                     ObserverDiscretization obs, bool delay) {
  const int n = plant.n();
  ScaledGains g = BandwidthGains(n, 1.0, kappa);
  LogScanOptions scan;
  scan.lo = 1e-2;
  scan.hi = 1e5;
  const SampledLoop loop{1.0 / rate, obs, delay};
  const IntervalSet set =
      SampledStableOmegaIntervals(plant, g, DisturbanceCompensation::kObserver, loop, scan);
  ASSERT_FALSE(set.empty());
  ASSERT_TRUE(set.intervals.back().verified);
  const double wmax = *set.sup();
  for (const double f : {0.97, 1.03}) {
    g.omega = f * wmax;
    const double rho =
        AnalyzeSampledStability(plant, ToPhysical(g), DisturbanceCompensation::kObserver, loop)
            .spectral_radius;
    SimulationRequest r;
    r.plant = plant;
    r.gains = g;
    r.trajectory = Trajectory(std::vector<AxisTrajectory>(n));  // sin(10 t)
    SimulationSettings& s = r.settings;
    s.mode = SimulationSettings::Mode::kSampled;
    s.sample_rate = rate;
    s.observer = obs;
    s.delay = delay;
    s.substeps = 20;
    // Long enough for the unstable mode to grow by e^40 (beyond any threshold).
    s.t_final = std::min(2e8 / rate, 40.0 / std::abs(std::log(rho)) / rate);
    for (VectorXd* v : {&s.x1, &s.x2, &s.u, &s.z1, &s.z2, &s.z3}) *v = VectorXd::Zero(n);
    const SimulationResult sim = Simulate(r);
    if (f < 1.0) {
      EXPECT_EQ(sim.status, SimulationResult::Status::kOk)
          << "omega " << g.omega << " rho " << rho << ": " << sim.message;
    } else {
      EXPECT_EQ(sim.status, SimulationResult::Status::kDiverged)
          << "omega " << g.omega << " rho " << rho;
    }
  }
}

TEST(SampledLoop, SimulatorIsBoundedBelowAndDivergesAboveTheSampledOmegaMax) {
  const Plant paper = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  ExpectSimulatorBracketsOmegaMax(paper, 0.1, 100.0, ObserverDiscretization::kZeroOrderHold, false);
  ExpectSimulatorBracketsOmegaMax(paper, 0.1, 50.0, ObserverDiscretization::kZeroOrderHold, true);
  Plant coupled = CoupledPlant();
  coupled.B_model = coupled.B;
  ExpectSimulatorBracketsOmegaMax(coupled, 0.2, 2000.0, ObserverDiscretization::kForwardEuler,
                                  true);
}

TEST(SteinCertificate, CertifiesAStableLoopWithItsDecay) {
  const Plant p = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  const PhysicalGains g = ToPhysical(BandwidthGains(1, 4.0, 0.1));
  const MatrixXd Ad =
      SampledLoopMatrix(p, g, DisturbanceCompensation::kObserver, SampledLoop{1e-3});
  const SteinCertificate c = SolveSteinCertificate(Ad);
  ASSERT_TRUE(c.certified);
  EXPECT_LT(c.decay_per_sample, 1.0);
  EXPECT_GE(c.decay_per_sample, Radius(Ad) - 1e-12);  // V decays no faster than ρ(A_d)^k
  EXPECT_LT(c.relative_residual, 1e-10);
  // Independent check: P ≻ 0 and P − A_dᵀPA_d ≻ 0 by eigenvalues.
  Eigen::SelfAdjointEigenSolver<MatrixXd> e1(c.P), e2(c.P - Ad.transpose() * c.P * Ad);
  EXPECT_GT(e1.eigenvalues().minCoeff(), 0.0);
  EXPECT_GT(e2.eigenvalues().minCoeff(), 0.0);
  // An unstable loop (ω above the continuous ω_max ≈ 36.27) has no certificate.
  const PhysicalGains gu = ToPhysical(BandwidthGains(1, 40.0, 0.1));
  EXPECT_FALSE(SolveSteinCertificate(
                   SampledLoopMatrix(p, gu, DisturbanceCompensation::kObserver, SampledLoop{1e-3}))
                   .certified);
}

}  // namespace
}  // namespace adrcert
