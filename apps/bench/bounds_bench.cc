// Benchmarks of the bounds (issue: perturbation bounds and cross-check). Release build:
//   build/bin/adrcert_bounds_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/lyapunov_bounds.h"
#include "adrcert/analysis/peak_bound.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/scenario_models.h"

namespace {

adrcert::Scenario Case() {
  return adrcert::ParseScenario(
      R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 10, "kappa": 0.5},
      "disturbance": {"q": {"type": "sine", "amplitude": 0.5, "omega": 2}},
      "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}, "simulation": {"t_final": 40}})");
}

// Λ_V, Γ_V and the ultimate bounds for one certified point (certificate given).
void BM_LyapunovBoundsPoint(benchmark::State& state) {
  const adrcert::Scenario s = Case();
  const adrcert::BoundInputs in = adrcert::DeriveBoundInputs(s);
  const adrcert::OptimizedCertificate oc = adrcert::SearchCertificate(s.plant, s.gains);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::ComputeLyapunovBounds(s.plant, s.gains, oc.Pc, oc.Po, 1.0, in).Gamma_V);
}
BENCHMARK(BM_LyapunovBoundsPoint)->Unit(benchmark::kMicrosecond);

void BM_TightBound(benchmark::State& state) {
  const adrcert::Scenario s = Case();
  const adrcert::BoundInputs in = adrcert::DeriveBoundInputs(s);
  for (auto _ : state)
    benchmark::DoNotOptimize(adrcert::ComputePeakBound(s.plant, s.gains, in).peak_e1[0]);
}
BENCHMARK(BM_TightBound)->Unit(benchmark::kMillisecond);

void BM_CrosscheckPaperPlant(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::DefaultScenario();
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::Crosscheck(s, false).sound);
}
BENCHMARK(BM_CrosscheckPaperPlant)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
