// Budgets and progress (numerics/run_control.h): a run stopped at its time limit says so
// and keeps what it computed; streamed rows equal recorded ones; metrics over a stopped
// run equal a full run's over the same span.

#include "adrcert/numerics/run_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "adrcert/io/scenario_json.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/region.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/tune.h"

namespace adrcert {
namespace {

Scenario Sampled(double t_final) {
  return ParseScenario(R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 20, "kappa": 0.2},
      "simulation": {"mode": "sampled", "sample_rate": 1e4, "t_final": )" +
                       std::to_string(t_final) + "}}");
}

TEST(RunControl, ValidatesTheBudget) {
  RunControl c;
  EXPECT_EQ(c.Validate(), "");  // infinity: no budget
  for (double bad : {0.0, -1.0, std::nan("")}) {
    c.max_seconds = bad;
    EXPECT_EQ(c.Validate().rfind("max_seconds = ", 0), 0u) << bad;
  }
  SimulationRequest r = MakeSimulationRequest(Sampled(1.0));
  r.control.max_seconds = -2.0;
  EXPECT_THROW(Simulate(r), std::invalid_argument);
  EXPECT_EQ(ToString(RunStatus::kComplete), "complete");
  EXPECT_EQ(ToString(RunStatus::kTimeLimit), "time_limit");
  EXPECT_EQ(ToString(SimulationResult::Status::kTimeLimit), "time_limit");
}

TEST(RunControl, SimulationStopsAtTheBudgetWithMetricsOfTheSpanRun) {
  // 2000 s at 10 kHz is 2e7 samples (tens of seconds): a 0.2 s budget stops it early.
  SimulationRequest r = MakeSimulationRequest(Sampled(2000.0));
  r.control.max_seconds = 0.2;
  double last_done = -1.0;
  r.control.progress = [&](double done, double total) {
    EXPECT_LE(done, total);
    EXPECT_EQ(total, 2000.0);
    last_done = done;
  };
  const SimulationResult a = Simulate(r);
  ASSERT_EQ(a.status, SimulationResult::Status::kTimeLimit);
  EXPECT_GT(a.t_end, 0.0);
  EXPECT_LT(a.t_end, 2000.0);
  EXPECT_GE(last_done, 0.0);
  // The tail (last 25 %) was not reached: its metrics are NaN, the others cover [0, t_end].
  EXPECT_TRUE(std::isnan(a.tail_max_zeta_bar));
  ASSERT_EQ(a.max_abs_e1.size(), 1);
  // The same span run in full gives the same max |e1| and ISE (the sampled loop is
  // deterministic, sample by sample).
  SimulationRequest b = MakeSimulationRequest(Sampled(a.t_end));
  const SimulationResult full = Simulate(b);
  ASSERT_EQ(full.status, SimulationResult::Status::kOk);
  EXPECT_NEAR(a.max_abs_e1[0], full.max_abs_e1[0], 1e-12 * full.max_abs_e1[0]);
  EXPECT_NEAR(a.ISE[0], full.ISE[0], 1e-9 * full.ISE[0]);
}

TEST(RunControl, StreamedRowsEqualRecordedRows) {
  SimulationRequest r = MakeSimulationRequest(Sampled(0.5));
  r.record = true;
  const SimulationResult rec = Simulate(r);
  std::vector<double> times;
  std::vector<std::vector<double>> rows;
  r.record = false;
  r.row_sink = [&](double t, const std::vector<double>& row) {
    times.push_back(t);
    rows.push_back(row);
  };
  const SimulationResult streamed = Simulate(r);
  EXPECT_TRUE(streamed.rows.empty());
  ASSERT_EQ(times.size(), rec.times.size());
  ASSERT_GT(times.size(), 10u);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(times[k], rec.times[k]);
    EXPECT_EQ(rows[k], rec.rows[k]);
  }
  EXPECT_EQ(rec.columns, SimulationColumns(1));
}

TEST(RunControl, RegionStopsWithinARowAtTheBudget) {
  // Past the budget no row starts and the row under way stops before its next point: with
  // one thread the computed points are the finished rows and a prefix of the next one.
  Scenario s =
      ParseScenario(R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 1, "kappa": 0.1}})");
  RegionOptions o;
  o.omega = {1e-2, 1e3, 64};
  o.kappa = {1e-3, 10.0, 64};
  o.threads = 1;
  o.control.max_seconds = 0.05;
  const RegionReport r = Region(s, o);
  EXPECT_EQ(r.status, RunStatus::kTimeLimit);
  EXPECT_LT(r.map.rows_done, 64);
  int computed = 0;
  for (const RegionPoint& p : r.map.points) computed += p.computed;
  EXPECT_GE(computed, r.map.rows_done * 64);
  EXPECT_LT(computed, (r.map.rows_done + 1) * 64);
  for (int i = 0; i < computed; ++i)
    EXPECT_TRUE(r.map.points[static_cast<std::size_t>(i)].computed);
  EXPECT_TRUE(r.omega_max_vs_T.empty());
}

TEST(RunControl, TuneKeepsTheBestPointFoundInTime) {
  Scenario s =
      ParseScenario(R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 5, "kappa": 0.1}})");
  RunControl c;
  c.max_seconds = 1e-3;
  const TuneResult r = Tune(s, {TuneObjective::kTight, c});
  EXPECT_EQ(r.status, RunStatus::kTimeLimit);
  EXPECT_LT(r.evaluations, 1 + 28 + 60);
  if (r.found) {
    EXPECT_GT(r.bound, 0.0);
  }
}

}  // namespace
}  // namespace adrcert
