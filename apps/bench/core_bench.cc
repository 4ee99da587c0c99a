// Benchmarks of the core analysis. Run a Release build:
//   build/bin/adrcert_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/interconnection.h"
#include "adrcert/analysis/paper_certificate.h"
#include "adrcert/analysis/robust_exact.h"
#include "adrcert/analysis/sampled_loop.h"
#include "adrcert/analysis/sampled_robust.h"
#include "adrcert/analysis/sampled_robust_certificate.h"
#include "adrcert/numerics/lyapunov.h"
#include "adrcert/numerics/positive_definite.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/numerics/verified.h"

namespace {

adrcert::Plant BenchPlant(int n) {
  Eigen::MatrixXd B = Eigen::MatrixXd::Identity(n, n);
  if (n == 2) B << 0.2, 0.05, 0.0, 1.0 / 30.0;
  return adrcert::MakePlant(B, Eigen::VectorXd::Constant(n, 0.1));
}

// Q_Y1 assembly at one ω (fixed κ: the scan's inner loop) + Cholesky decision.
void BM_QY1Point(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const adrcert::Plant plant = BenchPlant(n);
  const adrcert::ScaledGains g = adrcert::BandwidthGains(n, 1.0, 0.01);
  const auto lyap = adrcert::SolveScaledLyapunov(g, adrcert::IdentityWeights(n));
  const adrcert::QY1Family family(plant, g, lyap.Pc, lyap.Po);
  Eigen::MatrixXd Q;
  double omega = 0.5;
  for (auto _ : state) {
    family.Evaluate(omega, Q);
    benchmark::DoNotOptimize(adrcert::CheckPositiveDefinite(Q).positive_definite);
    omega = omega < 100.0 ? omega * 1.001 : 0.5;
  }
}
BENCHMARK(BM_QY1Point)->Arg(1)->Arg(2);

// The verified Hurwitz decision (Lyapunov inertia) of one closed-loop matrix, at a point
// well inside the stable set (ω = 4) and near its edge (ω = 0.99999·ω_max = 336.125),
// where iterative refinement is needed. Target: ≤ 50 µs for one axis.
void BM_VerifyHurwitz(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double omega = state.range(1) == 0 ? 4.0 : 336.128452535848 * (1 - 1e-5);
  const adrcert::Plant plant = BenchPlant(n);
  const Eigen::MatrixXd M = adrcert::InterconnectionMatrix(
      plant, adrcert::ToPhysical(adrcert::BandwidthGains(n, omega, 0.01)),
      adrcert::DisturbanceCompensation::kObserver);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::VerifyHurwitz(M).decision);
}
BENCHMARK(BM_VerifyHurwitz)->Args({1, 0})->Args({1, 1})->Args({2, 0});

// Full Q_Y1 from scratch (block formula, including κ-dependent blocks) + Cholesky.
void BM_QY1FromScratch(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const adrcert::Plant plant = BenchPlant(n);
  adrcert::ScaledGains g = adrcert::BandwidthGains(n, 1.0, 0.01);
  const auto lyap = adrcert::SolveScaledLyapunov(g, adrcert::IdentityWeights(n));
  for (auto _ : state) {
    const Eigen::MatrixXd Q = adrcert::QY1Matrix(plant, g, lyap.Pc, lyap.Po);
    benchmark::DoNotOptimize(adrcert::CheckPositiveDefinite(Q).positive_definite);
  }
}
BENCHMARK(BM_QY1FromScratch)->Arg(1)->Arg(2);

// Spectral abscissa of the closed loop at one ω: build the interconnection + eigenvalues.
void BM_SpectralAbscissaPoint(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const adrcert::Plant plant = BenchPlant(n);
  adrcert::ScaledGains g = adrcert::BandwidthGains(n, 1.0, 0.01);
  for (auto _ : state) {
    const Eigen::MatrixXd M = adrcert::InterconnectionMatrix(
        plant, adrcert::ToPhysical(g), adrcert::DisturbanceCompensation::kObserver);
    benchmark::DoNotOptimize(adrcert::SpectralAbscissa(M));
    g.omega = g.omega < 100.0 ? g.omega * 1.001 : 0.5;
  }
}
BENCHMARK(BM_SpectralAbscissaPoint)->Arg(1)->Arg(2);

void BM_Lyapunov(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  std::srand(7);
  Eigen::MatrixXd H = Eigen::MatrixXd::Random(N, N);
  H -= (H.eigenvalues().real().maxCoeff() + 1.0) * Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(N, N);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::SolveContinuousLyapunov(H, Q).P(0, 0));
}
BENCHMARK(BM_Lyapunov)->Arg(6)->Arg(60);

void BM_StableOmegaIntervals(benchmark::State& state) {
  const adrcert::Plant plant = BenchPlant(1);
  const adrcert::ScaledGains g = adrcert::BandwidthGains(1, 1.0, 0.01);
  for (auto _ : state)
    benchmark::DoNotOptimize(adrcert::StableOmegaIntervals(
        plant, g, adrcert::DisturbanceCompensation::kObserver, adrcert::LogScanOptions{}));
}
BENCHMARK(BM_StableOmegaIntervals)->Unit(benchmark::kMillisecond);

// A 2 × 2 box verdict with its proof (target ≤ 50 ms): s ∈ [0.8, 1.25], T ∈ [5, 20] ms on
// one axis at ω = 4 (well inside: one sub-box) and ω = 40 (nearer the robust edge: a few).
void BM_RobustBoxVerdict(benchmark::State& state) {
  adrcert::RobustBox b;
  b.B_ref = b.B_model = Eigen::MatrixXd::Ones(1, 1);
  b.s_lo = Eigen::VectorXd::Constant(1, 0.8);
  b.s_hi = Eigen::VectorXd::Constant(1, 1.25);
  b.T_lo = Eigen::VectorXd::Constant(1, 0.005);
  b.T_hi = Eigen::VectorXd::Constant(1, 0.02);
  b.friction_lo = b.friction_hi = b.compensation_lo = b.compensation_hi =
      Eigen::VectorXd::Zero(1);
  const adrcert::PhysicalGains g = adrcert::ToPhysical(
      adrcert::BandwidthGains(1, static_cast<double>(state.range(0)), 0.3));
  for (auto _ : state) {
    const adrcert::RobustExactResult r = adrcert::AnalyzeRobustExact(b, g);
    if (!r.stable) state.SkipWithError("the box was not proved stable");
    benchmark::DoNotOptimize(r.cells);
  }
}
BENCHMARK(BM_RobustBoxVerdict)->Arg(4)->Arg(40)->Unit(benchmark::kMillisecond);

// The sampled loop's enclosed one-step map (one axis, ZOH, delay): the price of the proof.
void BM_EnclosedSampledLoopMatrix(benchmark::State& state) {
  const adrcert::Plant plant = BenchPlant(1);
  const adrcert::PhysicalGains g = adrcert::ToPhysical(adrcert::BandwidthGains(1, 400.0, 0.1));
  const adrcert::SampledLoop loop{1e-4, adrcert::ObserverDiscretization::kZeroOrderHold, true};
  for (auto _ : state)
    benchmark::DoNotOptimize(adrcert::EnclosedSampledLoopMatrix(
        plant, g, adrcert::DisturbanceCompensation::kObserver, loop));
}
BENCHMARK(BM_EnclosedSampledLoopMatrix)->Unit(benchmark::kMicrosecond);

// The telescope's Table 2 gains (physical, both axes).
adrcert::PhysicalGains TelescopeGains() {
  adrcert::PhysicalGains g;
  g.Kp = Eigen::Vector2d(225, 225);
  g.Kd = Eigen::Vector2d(24, 24);
  g.K1 = Eigen::Vector2d(1200, 240);
  g.K2 = Eigen::Vector2d(570000, 22800);
  g.K3 = Eigen::Vector2d(1e8, 800000);
  return g;
}

// The largest stable sample period of the telescope's two axes (Table 2 gains, T = 0.5 ms
// assumed, ZOH observer) with every shorter period proved by the guardian covering: the
// sampled part of `certify` on telescope/50vs_hu_reference.json.
void BM_SamplePeriodLimitWithCovering(benchmark::State& state) {
  const adrcert::Plant plant = adrcert::MakePlant(
      Eigen::Vector2d(0.2, 1.0 / 30.0).asDiagonal().toDenseMatrix(), Eigen::Vector2d(5e-4, 5e-4));
  const adrcert::PhysicalGains g = TelescopeGains();
  for (auto _ : state) {
    const adrcert::SamplePeriodLimit lim = adrcert::MaxStableSamplePeriod(
        plant, g, adrcert::DisturbanceCompensation::kObserver,
        adrcert::ObserverDiscretization::kZeroOrderHold, false);
    if (!lim.interior_proved) state.SkipWithError("the periods were not all proved");
    benchmark::DoNotOptimize(lim.period);
  }
}
BENCHMARK(BM_SamplePeriodLimitWithCovering)->Unit(benchmark::kMillisecond);

// The telescope's two axes (Table 2 gains, 10 kHz, ZOH observer) for every fixed plant of the
// box B_scale [0.8, 1.25] (one s) × T [0.3, 0.7] ms on each axis: the verdict of
// `certify`'s sampled.robust.exact (docs/theory.md §10, "The uncertain sampled loop").
adrcert::RobustBox TelescopeSampledBox() {
  adrcert::RobustBox box;
  box.B_ref = Eigen::Vector2d(0.2, 1.0 / 30.0).asDiagonal().toDenseMatrix();
  box.B_model = box.B_ref;
  box.s_lo = Eigen::Vector2d(0.8, 0.8);
  box.s_hi = Eigen::Vector2d(1.25, 1.25);
  box.T_lo = Eigen::Vector2d(3e-4, 3e-4);
  box.T_hi = Eigen::Vector2d(7e-4, 7e-4);
  return box;
}

void BM_SampledRobustExactTelescopeBox(benchmark::State& state) {
  const adrcert::RobustBox box = TelescopeSampledBox();
  const adrcert::PhysicalGains g = TelescopeGains();
  const adrcert::SampledLoop loop{1e-4, adrcert::ObserverDiscretization::kZeroOrderHold, false};
  for (auto _ : state) {
    const adrcert::SampledRobustExact r = adrcert::AnalyzeSampledRobustExact(box, g, loop);
    if (!r.outcome.proved()) state.SkipWithError("the box was not proved");
    benchmark::DoNotOptimize(r.cells);
  }
}
BENCHMARK(BM_SampledRobustExactTelescopeBox)->Unit(benchmark::kMillisecond);

// The same box: the verdict and the search for one V for the plant switching inside it
// (sampled.robust.certified), as `certify` computes both. Target: ≤ 200 ms. The counter
// `certified` says whether the search found the V (on this box it does not: cell_budget, the
// SDP's candidates are not proved on the cells).
void BM_SampledRobustVerdictAndCertificateTelescopeBox(benchmark::State& state) {
  const adrcert::RobustBox box = TelescopeSampledBox();
  const adrcert::PhysicalGains g = TelescopeGains();
  const adrcert::SampledLoop loop{1e-4, adrcert::ObserverDiscretization::kZeroOrderHold, false};
  bool certified = false;
  for (auto _ : state) {
    const adrcert::SampledRobustExact r = adrcert::AnalyzeSampledRobustExact(box, g, loop);
    const adrcert::SampledRobustCertificate c = adrcert::CertifySampledRobust(box, g, loop);
    if (!r.outcome.proved()) state.SkipWithError("the box was not proved");
    certified = c.certified();
    benchmark::DoNotOptimize(c.margin);
  }
  state.counters["certified"] = certified ? 1.0 : 0.0;
}
BENCHMARK(BM_SampledRobustVerdictAndCertificateTelescopeBox)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
