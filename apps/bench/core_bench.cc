// Benchmarks of the core analysis (issue: core analysis). Run a Release build:
//   build/bin/adrcert_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/interconnection.h"
#include "adrcert/analysis/paper_certificate.h"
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
// where iterative refinement is needed. Target (issue 14): ≤ 50 µs for one axis.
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

}  // namespace

BENCHMARK_MAIN();
