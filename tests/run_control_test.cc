// Budgets and progress (numerics/run_control.h): a run stopped at its time limit says so
// and keeps what it computed; streamed rows equal recorded ones; metrics over a stopped
// run equal a full run's over the same span.

#include "adrcert/numerics/run_control.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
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
  EXPECT_EQ(ToString(Termination::kComplete), "complete");
  EXPECT_EQ(ToString(Termination::kTimeLimit), "time_limit");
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
  const RegionSummary r = Region(s, o);
  EXPECT_EQ(r.termination, Termination::kTimeLimit);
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
  const TuneSummary r = Tune(s, {TuneObjective::kTight, c});
  EXPECT_EQ(r.termination, Termination::kTimeLimit);
  EXPECT_LT(r.evaluations, 1 + 28 + 60);
  if (r.found) {
    EXPECT_GT(r.bound, 0.0);
  }
}

// A staged workflow cut by its budget (here a cancel hook that turns true at its third poll,
// which is deterministic where a clock is not): the stages begun are the full run's, the
// others are named, their claims undecided by the time limit, their JSON sections null.
TEST(RunControl, CertifyReportsTheStagesItDidNotBegin) {
  const Scenario s = DefaultScenario();
  const CertifySummary full = Certify(s);
  EXPECT_EQ(full.completion.termination, Termination::kComplete);
  EXPECT_TRUE(full.completion.not_computed.empty());
  CertifyOptions o;
  int polls = 0;
  o.control.cancel = [&] { return ++polls > 2; };  // nominal, optimized: begun; robust: not
  const CertifySummary part = Certify(s, o);
  EXPECT_EQ(part.completion.termination, Termination::kTimeLimit);
  EXPECT_EQ(
      part.completion.not_computed,
      (std::vector<std::string>{"robust.exact", "robust.certified", "robust.parameter_dependent"}));
  EXPECT_EQ(part.exact.verdict, full.exact.verdict);
  EXPECT_EQ(part.optimized.margin, full.optimized.margin);
  EXPECT_EQ(part.verdicts.optimized.verdict, full.verdicts.optimized.verdict);
  EXPECT_EQ(full.verdicts.robust_exact.verdict, Verdict::kProved);
  for (const Outcome* v : {&part.verdicts.robust_exact, &part.verdicts.robust_certified,
                           &part.verdicts.robust_parameter_dependent}) {
    EXPECT_EQ(v->verdict, Verdict::kUndecided);
    EXPECT_EQ(v->termination, Termination::kTimeLimit);
  }
  const nlohmann::json j = CertifyValue(s, part);
  EXPECT_EQ(j["termination"], "time_limit");
  EXPECT_TRUE(j["robust"]["exact"].is_null());
  EXPECT_TRUE(j["robust"]["certified"].is_null());
  EXPECT_FALSE(j["optimized_certificate"].is_null());
  EXPECT_EQ(j["optimized_certificate"], CertifyValue(s, full)["optimized_certificate"]);
  EXPECT_NE(CertifyText(s, part).find("not computed: robust.exact"), std::string::npos);
  EXPECT_EQ(CertifyValue(s, full)["termination"], "complete");
}

TEST(RunControl, BandwidthReportsTheStagesItDidNotBegin) {
  const Scenario s = DefaultScenario();
  BandwidthOptions o;
  const BandwidthSummary full = Bandwidth(s, o);
  EXPECT_EQ(full.completion.termination, Termination::kComplete);
  int polls = 0;
  o.control.cancel = [&] { return ++polls > 1; };  // only the exact set
  const BandwidthSummary part = Bandwidth(s, o);
  EXPECT_EQ(part.completion.not_computed,
            (std::vector<std::string>{"paper_certificate", "optimized_certificate", "robust.exact",
                                      "robust.certified", "robust.parameter_dependent"}));
  EXPECT_TRUE(part.optimized.empty());
  EXPECT_TRUE(part.robust_exact.empty());
  // The exact set's own proofs are the full run's; its tail is closed by the certificate's
  // edge only in the full run.
  ASSERT_FALSE(part.exact.empty());
  EXPECT_EQ(part.exact.intervals.front().hi, full.exact.intervals.front().hi);
  const nlohmann::json j = BandwidthValue(s, part);
  EXPECT_TRUE(j["optimized_certificate"].is_null());
  EXPECT_TRUE(j["robust"]["exact"].is_null());
  EXPECT_EQ(j["exact"]["omega_intervals"], BandwidthValue(s, full)["exact"]["omega_intervals"]);
}

// bandwidth's robust exact proof polls the budget between its coverings: cut there, the set
// keeps the search's interval, unproved, and the stage is listed in cut_short (docs/json.md).
TEST(RunControl, BandwidthCutsTheRobustProofShortAndSaysSo) {
  Scenario s = DefaultScenario();
  Uncertainty u;
  u.B_scale_lo = Eigen::VectorXd::Constant(1, 0.9);  // s ≠ 1: not read off the nominal set
  u.B_scale_hi = Eigen::VectorXd::Constant(1, 1.1);
  u.T_lo = Eigen::VectorXd::Zero(1);
  u.T_hi = s.plant.T;
  s.uncertainty = u;
  s.gains.kappa = 0.1;  // a set the covering proves (at κ = 0.01 it stops short of the edge)
  BandwidthOptions o;
  const BandwidthSummary full = Bandwidth(s, o);
  ASSERT_FALSE(full.robust_exact.empty());
  ASSERT_EQ(full.robust_exact.intervals.front().interior, kInteriorByCovering);
  EXPECT_TRUE(full.completion.cut_short.empty());
  int polls = 0;
  // Begin ×3 (nominal, certificates, robust.exact), one covering, then the budget is spent.
  o.control.cancel = [&] { return ++polls > 4; };
  const BandwidthSummary part = Bandwidth(s, o);
  EXPECT_EQ(part.completion.termination, Termination::kTimeLimit);
  EXPECT_EQ(part.completion.cut_short, (std::vector<std::string>{"robust.exact"}));
  EXPECT_EQ(part.completion.not_computed,
            (std::vector<std::string>{"robust.certified", "robust.parameter_dependent"}));
  ASSERT_FALSE(part.robust_exact.empty());
  EXPECT_TRUE(part.robust_exact.intervals.front().interior.empty());  // unproved, labelled
  EXPECT_FALSE(part.robust_exact.intervals.front().verified);
  const nlohmann::json j = BandwidthValue(s, part);
  EXPECT_EQ(j["cut_short"], nlohmann::json::array({"robust.exact"}));
  EXPECT_EQ(j["robust"]["exact"]["interior_proved"][0], false);
  EXPECT_EQ(BandwidthValue(s, full)["cut_short"], nlohmann::json::array());
  EXPECT_NE(BandwidthText(s, part).find("cut short (its unproved parts undecided): robust.exact"),
            std::string::npos);
}

}  // namespace
}  // namespace adrcert
