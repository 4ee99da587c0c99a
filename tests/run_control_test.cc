// Budgets and progress (numerics/run_control.h): a run stopped at its time limit says so
// and keeps what it computed; streamed rows equal recorded ones; metrics over a stopped
// run equal a full run's over the same span.

#include "adrcert/numerics/run_control.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "adrcert/analysis/certificate.h"
#include "adrcert/analysis/robust_loop.h"
#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/simulation/simulation.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/region.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/tune.h"
#include "adrcert/workflows/work_budget.h"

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
// certify and bandwidth beyond 8 axes (workflows/work_budget.h): up to 8 the caller's control
// as given; from 9 to 16 a budget, 120 s unless the caller gives one; beyond 16 refused.
TEST(RunControl, BeyondEightAxesTheBudgetDefaultsTo120Seconds) {
  const auto axes = [](int n) {
    Scenario s = DefaultScenario();
    s.plant = MakePlant(Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Constant(n, 0.1));
    return s;
  };
  RunControl none, given;
  given.max_seconds = 5.0;
  bool defaulted = true;
  EXPECT_FALSE(std::isfinite(StagedRunControl(axes(8), none, "certify", &defaulted).max_seconds));
  EXPECT_FALSE(defaulted);
  EXPECT_EQ(StagedRunControl(axes(9), none, "certify", &defaulted).max_seconds,
            kDefaultSecondsBeyondAxes);
  EXPECT_TRUE(defaulted);
  EXPECT_EQ(kDefaultSecondsBeyondAxes, 120.0);
  EXPECT_EQ(StagedRunControl(axes(16), given, "bandwidth", &defaulted).max_seconds, 5.0);
  EXPECT_FALSE(defaulted);
  try {
    (void)StagedRunControl(axes(17), none, "bandwidth", &defaulted);
    ADD_FAILURE() << "17 axes accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("17x17 matrix: expected at most 16 axes for bandwidth"),
              std::string::npos)
        << e.what();
  }
}

TEST(RunControl, CertifyReportsTheStagesItDidNotBegin) {
  const Scenario s = DefaultScenario();
  const CertifySummary full = Certify(s);
  EXPECT_EQ(full.completion.termination, Termination::kComplete);
  EXPECT_TRUE(full.completion.not_computed.empty());
  CertifyOptions o;
  int polls = 0;
  // Nominal and optimized begun (the optimized search cut at its first poll inside); the
  // robust stages not.
  o.control.cancel = [&] { return ++polls > 2; };
  const CertifySummary part = Certify(s, o);
  EXPECT_EQ(part.completion.termination, Termination::kTimeLimit);
  EXPECT_EQ(
      part.completion.not_computed,
      (std::vector<std::string>{"robust.exact", "robust.certified", "robust.parameter_dependent"}));
  EXPECT_EQ(part.completion.cut_short,
            (std::vector<std::string>{"optimized_certificate", "bounds"}));
  EXPECT_EQ(part.exact.verdict, full.exact.verdict);
  EXPECT_LE(part.optimized.margin, full.optimized.margin);
  EXPECT_EQ(part.optimized.solver_note, "stopped at the time limit");
  EXPECT_EQ(part.verdicts.optimized.termination, Termination::kTimeLimit);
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
  EXPECT_EQ(j["cut_short"], nlohmann::json::array({"optimized_certificate", "bounds"}));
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

// The smallest k in [lo, hi] with done(k), for done monotone in k (false, then true): the
// number of polls a cancel lets pass before a stage of interest begins.
template <class Done>
int FirstPollCount(int lo, int hi, Done done) {
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (done(mid))
      hi = mid;
    else
      lo = mid + 1;
  }
  return lo;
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
  // The certificates' stage polls at each Newton step of its SDPs: find the first poll count
  // at which robust.exact begins; one covering more, then the budget is spent.
  const auto run = [&](int k) {
    BandwidthOptions ok = o;
    int polls = 0;
    ok.control.cancel = [&] { return ++polls > k; };
    return Bandwidth(s, ok);
  };
  const int k0 =
      FirstPollCount(0, 100000, [&](int k) { return run(k).completion.computed("robust.exact"); });
  const BandwidthSummary part = run(k0 + 1);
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

// The coupled friction box of docs/benchmarks.md: two coupled axes, a common gain s in
// [0.8, 1.25] and a friction slope in [0, 0.5] per axis (8 vertices).
Scenario CoupledFrictionBox() {
  return ParseScenario(R"({"plant": {"B": [[1.0, 0.3], [0.3, 0.8]], "T": [0.1, 0.1]},
      "gains": {"omega": 1.0, "kappa": 0.05},
      "disturbance": {"friction": {"fc": [0.05, 0.05], "ft": 10.0}},
      "uncertainty": {"B_scale": [0.8, 1.25]}})");
}

// The smallest eigenvalue of −(AᵀP + PA) − 2αP over the certificate's vertices (the decrease
// V' ≤ −2αV holds at every vertex when it is ≥ 0), in double precision.
double WorstDecrease(const RobustCertify& r, const PhysicalGains& g) {
  double worst = std::numeric_limits<double>::infinity();
  const RobustCertificate& c = r.certified;
  for (const RobustVertex& v : c.vertices) {
    const Eigen::MatrixXd A = RobustLoopMatrix(r.box, g, v.point);
    const Eigen::MatrixXd M = -(A.transpose() * c.P + c.P * A) - 2.0 * c.decay_rate * c.P;
    worst =
        std::min(worst, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose()))
                            .eigenvalues()
                            .minCoeff());
  }
  return worst;
}

// certify's robust stages poll the budget inside (the covering before each sub-box, the
// certificate search before each SDP and each Newton step). Cut at 50 polls of a full run, a cut
// robust exact verdict is never "stable", and a cut certificate search either keeps a V whose rate
// holds at every vertex or is undecided.
TEST(RunControl, CertifyRobustStagesCutAtEveryPollKeepOnlyWhatTheyVerified) {
  const Scenario s = CoupledFrictionBox();
  const PhysicalGains g = s.physical();
  CertifyOptions counting;
  int total = 0;
  counting.control.cancel = [&] { return ++total < 0; };
  const CertifySummary full = Certify(s, counting);
  ASSERT_TRUE(full.robust.exact.stable);
  ASSERT_TRUE(full.robust.certified.certified());
  // The robust stages come last (the optimized certificate's and the bound tuning's polls,
  // over a thousand, come before); their certificate searches poll at every Newton step. The
  // first 10 polls of robust.exact and of robust.certified, and 30 spread over the rest.
  const auto run = [&](int k) {
    CertifyOptions o;
    int polls = 0;
    o.control.cancel = [&] { return ++polls > k; };
    return Certify(s, o);
  };
  const int k_exact =
      FirstPollCount(0, total, [&](int k) { return run(k).completion.computed("robust.exact"); });
  const int k_certified = FirstPollCount(
      k_exact, total, [&](int k) { return run(k).completion.computed("robust.certified"); });
  std::vector<int> ks;
  for (int j = 0; j < 10; ++j) ks.insert(ks.end(), {k_exact + j, k_certified + j});
  for (int j = 1; j <= 30; ++j)
    ks.push_back(k_certified + 10 + (total - k_certified - 10) * j / 30);
  int exact_cut = 0, certificate_kept = 0, certificate_undecided = 0;
  for (const int k : ks) {
    const CertifySummary part = run(k);
    if (part.completion.cut("robust.exact")) {
      ++exact_cut;
      EXPECT_FALSE(part.robust.exact.stable) << k;
      EXPECT_NE(part.verdicts.robust_exact.verdict, Verdict::kProved) << k;
    } else if (part.completion.computed("robust.exact")) {
      EXPECT_EQ(part.robust.exact.stable, full.robust.exact.stable) << k;
    }
    if (part.completion.cut("robust.certified")) {
      EXPECT_EQ(part.verdicts.robust_certified.termination, Termination::kTimeLimit) << k;
      const RobustCertificate& c = part.robust.certified;
      if (c.certified()) {
        ++certificate_kept;
        EXPECT_GT(c.decay_rate, 0.0) << k;
        EXPECT_LE(c.decay_rate, full.robust.certified.decay_upper_bound) << k;
        EXPECT_GE(WorstDecrease(part.robust, g), 0.0) << k;
      } else {
        ++certificate_undecided;
        EXPECT_EQ(c.status, RobustCertificate::Status::kUndecided) << k;
      }
    }
  }
  std::printf(
      "[run control] certify cut at %zu of its %d polls: robust.exact cut %d times, the "
      "certificate search %d times with a V kept, %d undecided\n",
      ks.size(), total, exact_cut, certificate_kept, certificate_undecided);
  EXPECT_GE(exact_cut, 1);
  EXPECT_GE(certificate_kept, 1);
  EXPECT_GE(certificate_undecided, 1);
}

// bandwidth's certified ω set polls the budget before each SDP: cut at every poll of its
// stage in turn, the set lies inside the full run's, its untested points count as undecided,
// and the text does not blame the stability boundary for them.
TEST(RunControl, BandwidthCertifiedSetCutAtEveryPollLiesInsideTheFullSet) {
  const Scenario s = ParseScenario(R"({"plant": {"B": 1, "T": 0.1},
      "gains": {"omega": 4, "kappa": 0.1}, "disturbance": {"friction": {"fc": 0.05, "ft": 10}},
      "uncertainty": {"B_scale": [0.9, 1.1], "T": [0, 0.1]}})");
  BandwidthOptions counting;
  int total = 0;
  counting.control.cancel = [&] { return ++total < 0; };
  const BandwidthSummary full = Bandwidth(s, counting);
  ASSERT_FALSE(full.robust_certified.empty());
  int cut = 0;
  const int step = std::max(7, total / 40);  // ~40 cuts (the SDPs poll at each Newton step)
  for (int k = 0; k <= total; k += step) {
    BandwidthOptions o;
    int polls = 0;
    o.control.cancel = [&] { return ++polls > k; };
    const BandwidthSummary part = Bandwidth(s, o);
    if (!part.completion.cut("robust.certified")) continue;
    ++cut;
    EXPECT_GT(part.robust_certified.undecided, 0) << k;
    for (const Interval& iv : part.robust_certified.intervals) {
      bool inside = false;
      for (const Interval& f : full.robust_certified.intervals)
        inside = inside || (iv.lo >= f.lo && iv.hi && f.hi && *iv.hi <= *f.hi);
      EXPECT_TRUE(inside) << k << ": [" << iv.lo << ", " << iv.hi.value_or(-1.0) << "]";
    }
    const std::string text = BandwidthText(s, part);
    EXPECT_NE(text.find("cut short (its unproved parts undecided): robust.certified"),
              std::string::npos)
        << k;
    if (part.robust_certified.empty()) {
      EXPECT_NE(text.find("the time budget ran out first"), std::string::npos) << k;
    }
  }
  std::printf("[run control] bandwidth: %d of %d budget points cut the certified set\n", cut,
              total / step + 1);
  EXPECT_GE(cut, 5);
}

// certify's optimized certificate and bound tuning poll the budget at each step of their
// searches: cut at every poll of the first stages in turn, the certificate reported is
// verified with a margin no better than the full search's, and the bounds stay those of a
// verified certificate.
TEST(RunControl, CertifyCertificateSearchCutAtEveryPollReportsAVerifiedCertificate) {
  const Scenario s = ParseScenario(R"({"plant": {"B": [[1.0, 0.3], [0.3, 0.8]], "T": [0.05, 0.1]},
      "gains": {"omega": 1.0, "kappa": 0.05, "observer": [[3, 3.1], 3, 1]}})");
  const CertifySummary full = Certify(s);
  ASSERT_TRUE(full.optimized.certified());
  int cut = 0, kept = 0;
  for (int k = 1; k <= 40; ++k) {
    CertifyOptions o;
    int polls = 0;
    o.control.cancel = [&] { return ++polls > k; };
    const CertifySummary part = Certify(s, o);
    if (!part.completion.cut("optimized_certificate")) continue;
    ++cut;
    EXPECT_EQ(part.verdicts.optimized.termination, Termination::kTimeLimit) << k;
    EXPECT_EQ(part.optimized.solver_note, "stopped at the time limit") << k;
    if (!part.optimized.certified()) continue;
    ++kept;
    EXPECT_TRUE(
        VerifyCertificate(s.plant, s.gains, part.optimized.Pc, part.optimized.Po).certified())
        << k;
    EXPECT_GT(part.optimized.margin, 0.0) << k;
    EXPECT_LE(part.optimized.margin, full.optimized.margin * (1.0 + 1e-9)) << k;
    if (part.bounds.tuned.found) {
      EXPECT_TRUE(part.bounds.tuned.bounds.valid) << k;
    }
  }
  std::printf(
      "[run control] certify: the certificate search cut at %d budget points, %d with a "
      "verified certificate\n",
      cut, kept);
  EXPECT_GE(cut, 10);
  EXPECT_GE(kept, 5);
}

}  // namespace
}  // namespace adrcert
