// Benchmarks of the bounds. Release build:
//   build/bin/adrcert_bounds_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "adrcert/analysis/certificate_search.h"
#include "adrcert/analysis/lyapunov_bounds.h"
#include "adrcert/analysis/peak_bound.h"
#include "adrcert/analysis/sampled_value_bound.h"
#include "adrcert/analysis/value_bound.h"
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

// The vertical telescope axis (docs/theory.md §9: B = 1/30, Table 2 gains, T = 0.5 ms assumed,
// fc = 0.15, ft = 1e3, 500 v_s reference) as one axis.
adrcert::Scenario VerticalAxis(const char* hu) {
  return adrcert::ParseScenario(std::string(R"({"plant": {"B": 0.0333333333333333, "T": 0.0005},
      "gains": {"Kp": 225, "Kd": 24, "K1": 240, "K2": 22800, "K3": 800000},
      "compensation": {"h_u": ")") +
                                hu + R"("},
      "disturbance": {"friction": {"fc": 0.15, "ft": 1000}},
      "trajectory": {"type": "sine", "amplitude": 0.17351071895878434, "omega": 0.20943951023931953}})");
}

// Target ≤ 5 ms: the value-bounded L1 bound of one telescope axis.
void BM_ValueBoundTelescopeAxis(benchmark::State& state) {
  adrcert::Scenario s = VerticalAxis("none");
  adrcert::ValueBoundInputs in = adrcert::DeriveValueBoundInputs(s);
  in.slope.resize(0);  // the value route alone
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::ComputeValueBoundedPeak(s.plant, s.physical(), s.compensation.w_c, in)
            .value_e1[0]);
}
BENCHMARK(BM_ValueBoundTelescopeAxis)->Unit(benchmark::kMillisecond);

// The value route plus the δ-split's invariant-ellipsoid LMI (reference compensation).
void BM_DeltaSplitTelescopeAxis(benchmark::State& state) {
  adrcert::Scenario s = VerticalAxis("reference");
  const adrcert::ValueBoundInputs in = adrcert::DeriveValueBoundInputs(s);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::ComputeValueBoundedPeak(s.plant, s.physical(), s.compensation.w_c, in)
            .split.status);
}
BENCHMARK(BM_DeltaSplitTelescopeAxis)->Unit(benchmark::kMillisecond);

// The sampled loop's value route (10 kHz, ZOH observer) for the same axis.
void BM_SampledValueBoundTelescopeAxis(benchmark::State& state) {
  const adrcert::Scenario s = VerticalAxis("none");
  const adrcert::ValueBoundInputs v = adrcert::DeriveValueBoundInputs(s);
  adrcert::SampledValueInputs in;
  in.xd1 = Eigen::VectorXd::Constant(1, 0.17351071895878434 * 0.20943951023931953);
  in.xd2 = v.feedforward;
  in.xd3 = v.feedforward_rate;
  in.plant = v.plant;
  in.compensation = in.compensation_rate = Eigen::VectorXd::Zero(1);
  const adrcert::SampledLoop loop{1e-4, adrcert::ObserverDiscretization::kZeroOrderHold, false};
  for (auto _ : state)
    benchmark::DoNotOptimize(
        adrcert::ComputeSampledValueBound(s.plant, s.physical(), s.compensation.w_c, loop, in)
            .peak_e1[0]);
}
BENCHMARK(BM_SampledValueBoundTelescopeAxis)->Unit(benchmark::kMillisecond);

void BM_CrosscheckPaperPlant(benchmark::State& state) {
  const adrcert::Scenario s = adrcert::DefaultScenario();
  for (auto _ : state) benchmark::DoNotOptimize(adrcert::Crosscheck(s).sound);
}
BENCHMARK(BM_CrosscheckPaperPlant)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
