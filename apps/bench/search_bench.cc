// Benchmarks of the certificate search. Release build:
//   build/bin/adrcert_search_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <cstdlib>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/robust_certificate.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/region.h"

namespace {

adrcert::Plant PaperPlant() {
  return adrcert::MakePlant(Eigen::MatrixXd::Ones(1, 1), Eigen::VectorXd::Constant(1, 0.1));
}

adrcert::Plant TelescopePlant() {
  Eigen::MatrixXd B(2, 2);
  B << 0.2, 0.0, 0.0, 1.0 / 30.0;
  return adrcert::MakePlant(B, Eigen::VectorXd::Constant(2, 5e-4));
}

adrcert::ScaledGains TelescopeGains() {
  adrcert::PhysicalGains pg;
  pg.Kp = Eigen::Vector2d(225, 225);
  pg.Kd = Eigen::Vector2d(24, 24);
  pg.K1 = Eigen::Vector2d(1.2e3, 2.4e2);
  pg.K2 = Eigen::Vector2d(5.7e5, 2.28e4);
  pg.K3 = Eigen::Vector2d(1e8, 0.8e6);
  return adrcert::ToScaled(pg, 400.0, 0.03);
}

// Full margin search at one point, cold (a fresh searcher: NLopt cold start included).
void BM_SearchCold_n1(benchmark::State& state) {
  const adrcert::Plant p = PaperPlant();
  const adrcert::ScaledGains g = adrcert::BandwidthGains(1, 10.0, 0.01);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::SearchCertificate(p, g).margin);
}
BENCHMARK(BM_SearchCold_n1)->Unit(benchmark::kMillisecond);

void BM_SearchCold_n2(benchmark::State& state) {
  const adrcert::Plant p = TelescopePlant();
  const adrcert::ScaledGains g = TelescopeGains();
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::SearchCertificate(p, g).margin);
}
BENCHMARK(BM_SearchCold_n2)->Unit(benchmark::kMillisecond);

// n coupled axes that do not split per modal axis: B = M⁻¹ with M_ij = 0.3^|i−j|, lags
// 0.05 … 0.1 s, K̄1 alternating 3 and 3.1 (docs/benchmarks.md's "unlike gains"), ω = 1,
// κ = 0.05: the whole margin search, its centers' Hessian from the basis's structure.
void BM_SearchCold_Coupled(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = std::pow(0.3, std::abs(i - j));
  const adrcert::Plant p =
      adrcert::MakePlant(M.inverse(), Eigen::VectorXd::LinSpaced(n, 0.05, 0.1));
  adrcert::ScaledGains g = adrcert::BandwidthGains(n, 1.0, 0.05);
  for (int i = 0; i < n; ++i) g.k1[i] = 3.0 + 0.1 * (i % 2);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::SearchCertificate(p, g).margin);
}
BENCHMARK(BM_SearchCold_Coupled)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond);

// Existence decision per point along a scan (warm-started from the previous point).
void BM_ExistsWarm_n1(benchmark::State& state) {
  const adrcert::Plant p = PaperPlant();
  adrcert::CertificateSearcher s(p, adrcert::BandwidthGains(1, 1.0, 0.01));
  double w = 0.01;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.Exists(w));
    w = w < 20.0 ? w * 1.05 : 0.01;
  }
}
BENCHMARK(BM_ExistsWarm_n1)->Unit(benchmark::kMicrosecond);

// The optimized certificate's ω set of the default plant (κ = 0.01): one SDP
// against the scan-and-bisection it replaced (kept as the test oracle), at bandwidth's
// settings (8 points per decade, tolerance 1e-8).
template <bool kBisection>
void OptimizedSet(benchmark::State& state, int n, bool reduce_axes = true) {
  const adrcert::Plant p =
      adrcert::MakePlant(Eigen::MatrixXd::Identity(n, n) + 0.2 * Eigen::MatrixXd::Ones(n, n) -
                             0.2 * Eigen::MatrixXd::Identity(n, n),
                         Eigen::VectorXd::Constant(n, 0.1));
  const adrcert::ScaledGains g = adrcert::BandwidthGains(n, 1.0, 0.01);
  adrcert::LogScanOptions scan;
  const adrcert::IntervalSet exact =
      adrcert::StableOmegaIntervals(p, g, adrcert::DisturbanceCompensation::kObserver, scan);
  scan.points_per_decade = 8;
  scan.relative_tolerance = 1e-8;
  adrcert::CertificateSearchOptions options;
  options.reduce_axes = reduce_axes;
  for (auto _ : state) {
    const adrcert::IntervalSet set =
        kBisection ? adrcert::OptimizedCertificateOmegaIntervalsByBisection(p, g, exact, scan)
                   : adrcert::OptimizedCertificateOmegaIntervals(p, g, exact, scan, options);
    benchmark::DoNotOptimize(set.sup());
  }
}
void BM_OptimizedSetOneSdp_n1(benchmark::State& state) { OptimizedSet<false>(state, 1); }
void BM_OptimizedSetBisection_n1(benchmark::State& state) { OptimizedSet<true>(state, 1); }
void BM_OptimizedSetOneSdp_n2(benchmark::State& state) { OptimizedSet<false>(state, 2); }
void BM_OptimizedSetBisection_n2(benchmark::State& state) { OptimizedSet<true>(state, 2); }
// n = 6 coupled axes (target: ≤ 300× the one-axis time). The axes are alike (one T, one
// K̄), so the edge is the one-axis SDP's and its lifted certificate is verified on the six
// axes (certified_edge.cc); _FullSdp solves the 250-variable SDP over all six instead, the
// cost wherever the axes differ and B is coupled.
void BM_OptimizedSetOneSdp_n6(benchmark::State& state) { OptimizedSet<false>(state, 6); }
void BM_OptimizedSetFullSdp_n6(benchmark::State& state) { OptimizedSet<false>(state, 6, false); }
BENCHMARK(BM_OptimizedSetOneSdp_n1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizedSetOneSdp_n6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizedSetFullSdp_n6)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizedSetBisection_n1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizedSetOneSdp_n2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OptimizedSetBisection_n2)->Unit(benchmark::kMillisecond);

// The three ω sets of `adrcert bandwidth` on the default scenario (library part).
void BM_BandwidthDefault(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::DefaultScenario();
  for (auto _ : state)
    benchmark::DoNotOptimize(adrcert::Bandwidth(s, adrcert::BandwidthOptions{}).optimized.sup());
}
BENCHMARK(BM_BandwidthDefault)->Unit(benchmark::kMillisecond);

// The same with the scenario sampled at 1 kHz (ZOH observer): the sampled ω set of
// docs/theory.md §10 on top (target: at most 2x BM_BandwidthDefault).
void BM_BandwidthDefaultSampled(benchmark::State& state) {
  adrcert::Scenario s = adrcert::DefaultScenario();
  s.simulation.mode = adrcert::SimulationSettings::Mode::kSampled;
  s.simulation.sample_rate = 1e3;
  for (auto _ : state)
    benchmark::DoNotOptimize(adrcert::Bandwidth(s, adrcert::BandwidthOptions{}).sampled->sup());
}
BENCHMARK(BM_BandwidthDefaultSampled)->Unit(benchmark::kMillisecond);

// docs/theory.md §11 (target ≤ 20 ms): the common-V certificate with
// the decay rate maximized for one axis, a 2×2 box (s ∈ [0.8, 1.25], T ∈ [0.05, 0.1] s) and
// friction (slope ∈ [0, 0.5]): 8 vertices; the paper plant's gains at ω = 4, κ = 0.1.
adrcert::RobustBox PaperBox() {
  adrcert::RobustBox b;
  b.B_ref = b.B_model = Eigen::MatrixXd::Ones(1, 1);
  b.s_lo = Eigen::VectorXd::Constant(1, 0.8);
  b.s_hi = Eigen::VectorXd::Constant(1, 1.25);
  b.T_lo = Eigen::VectorXd::Constant(1, 0.05);
  b.T_hi = Eigen::VectorXd::Constant(1, 0.1);
  b.friction_lo = b.compensation_lo = b.compensation_hi = Eigen::VectorXd::Zero(1);
  b.friction_hi = Eigen::VectorXd::Constant(1, 0.5);
  return b;
}

void BM_RobustCertificateAxis(benchmark::State& state) {
  const adrcert::RobustBox b = PaperBox();
  const adrcert::PhysicalGains g = adrcert::ToPhysical(adrcert::BandwidthGains(1, 4.0, 0.1));
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::SearchRobustCertificate(b, g).decay_rate);
}
BENCHMARK(BM_RobustCertificateAxis)->Unit(benchmark::kMillisecond);

// `bandwidth` on the default scenario with that box and friction (target ≤ 200 ms; the
// default box of BM_BandwidthDefault, T ∈ [0, T], is included there).
void BM_BandwidthRobustBox(benchmark::State& state) {
  adrcert::Scenario s = adrcert::DefaultScenario();
  adrcert::Uncertainty u;
  u.B_scale_lo = Eigen::VectorXd::Constant(1, 0.8);
  u.B_scale_hi = Eigen::VectorXd::Constant(1, 1.25);
  u.T_lo = Eigen::VectorXd::Constant(1, 0.05);
  u.T_hi = Eigen::VectorXd::Constant(1, 0.1);
  s.uncertainty = u;
  adrcert::Friction f;
  f.fc = Eigen::VectorXd::Constant(1, 5e-4);
  f.ft = 1e3;
  s.disturbance.friction = f;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::Bandwidth(s, adrcert::BandwidthOptions{}).robust_certified.sup());
}
BENCHMARK(BM_BandwidthRobustBox)->Unit(benchmark::kMillisecond);

// The 2-axis coupled box with friction of docs/benchmarks.md ("Coupled axes"): its robust
// certified set is a scan of existence tests, most refuted by the pencil condition (theory
// §11). Target (in the scale issue's terms): within 100× `BM_BandwidthDefault`.
void BM_BandwidthCoupledFrictionBox(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::ParseScenario(
      R"({"plant": {"B": [[1.0, 0.3], [0.3, 0.8]], "T": [0.1, 0.1]},
          "gains": {"omega": 1.0, "kappa": 0.05},
          "disturbance": {"friction": {"fc": [0.05, 0.05], "ft": 10.0}},
          "uncertainty": {"B_scale": [0.8, 1.25]}})");
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::Bandwidth(s, adrcert::BandwidthOptions{}).robust_certified.sup());
}
BENCHMARK(BM_BandwidthCoupledFrictionBox)->Unit(benchmark::kMillisecond);

void BM_RegionMap64(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::DefaultScenario();
  adrcert::RegionOptions o;
  o.omega = {1e-2, 1e3, 64};
  o.kappa = {1e-3, 10.0, 64};
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::ComputeRegionMap(s, o).points.size());
}
BENCHMARK(BM_RegionMap64)->Unit(benchmark::kSecond)->Iterations(1);

// The certified map alone (one SDP per κ row, no per-point margins): target ≤ 1 s.
void BM_RegionMap64NoMargins(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::DefaultScenario();
  adrcert::RegionOptions o;
  o.omega = {1e-2, 1e3, 64};
  o.kappa = {1e-3, 10.0, 64};
  o.margins = false;
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::ComputeRegionMap(s, o).points.size());
}
BENCHMARK(BM_RegionMap64NoMargins)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
