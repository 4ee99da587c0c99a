// Benchmarks of the closed-loop simulator. Release build:
//   build/bin/adrcert_sim_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "adrcert/io/scenario_json.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/scenario_models.h"

#ifndef ADRCERT_SOURCE_DIR
#define ADRCERT_SOURCE_DIR "."
#endif

namespace {

adrcert::SimulationRequest Paper(bool sampled) {
  adrcert::Scenario s = adrcert::LoadScenarioFile(
      std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/paper_sim/T0.1_w4_wcon.json");
  s.simulation.t_final = 10.0;
  s.simulation.rtol = 1e-8;
  if (sampled) {
    s.simulation.mode = adrcert::SimulationSettings::Mode::kSampled;
    s.simulation.sample_rate = 1e4;
  }
  return adrcert::MakeSimulationRequest(s);
}

void BM_PaperSampled10kHz_10s(benchmark::State& state) {
  const auto req = Paper(true);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::Simulate(req).ISE[0]);
}
BENCHMARK(BM_PaperSampled10kHz_10s)->Unit(benchmark::kMillisecond);

void BM_PaperContinuous_rtol1e8_10s(benchmark::State& state) {
  const auto req = Paper(false);
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::Simulate(req).ISE[0]);
}
BENCHMARK(BM_PaperContinuous_rtol1e8_10s)->Unit(benchmark::kMillisecond);

void BM_Telescope10kHz_30s(benchmark::State& state) {
  const auto req = adrcert::MakeSimulationRequest(
      adrcert::LoadScenarioFile(std::string(ADRCERT_SOURCE_DIR) +
                                "/notebooks-data/scenarios/telescope/50vs_hu_estimate.json"));
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::Simulate(req).ISE[0]);
}
BENCHMARK(BM_Telescope10kHz_30s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
