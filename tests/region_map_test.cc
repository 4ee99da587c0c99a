#include <gtest/gtest.h>

#include <algorithm>

#include "adrcert/analysis/interconnection.h"
#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/numerics/spectral.h"
#include "adrcert/workflows/region.h"

namespace adrcert {
namespace {

// Beyond 8 axes region runs under a budget (docs/cli.md "Size limits"): 9 coupled axes
// (B_model = B, alike gains: the modal split, theory §7 and §11) on a 6×4 grid with a 1 s
// budget (the whole map takes ~4 s on the development machine). Whatever it computed holds:
// each κ row's computed points are a prefix of the row, every computed point's exact verdict
// is the sign of the loop's spectral abscissa computed here, a certified point is exactly
// stable, and the summary carries the budget it had.
TEST(RegionMap, BeyondEightAxesRunsUnderABudgetAndKeepsWhatItComputed) {
  const int n = 9;
  std::string B = "[", T = "[";
  for (int i = 0; i < n; ++i) {
    B += std::string(i ? ", " : "") + "[";
    for (int j = 0; j < n; ++j)  // diagonally dominant, coupled
      B += std::string(j ? ", " : "") + (i == j ? "1.0" : (std::abs(i - j) == 1 ? "0.2" : "0"));
    B += "]";
    T += std::string(i ? ", " : "") + std::to_string(0.05 + 0.005 * i);
  }
  const Scenario s = ParseScenario(R"({"plant": {"B": )" + B + "], \"T\": " + T +
                                   R"(]}, "gains": {"omega": 1, "kappa": 0.05}})");
  RegionOptions o;
  o.omega = {1.0, 30.0, 6};
  o.kappa = {0.01, 1.0, 4};
  o.control.max_seconds = 1.0;
  const RegionSummary r = Region(s, o);
  EXPECT_EQ(r.budget_seconds, 1.0);
  EXPECT_FALSE(r.budget_default);
  const std::size_t nw = r.map.omega.size();
  int computed = 0, rows_whole = 0;
  for (std::size_t ik = 0; ik < r.map.kappa.size(); ++ik) {
    bool prefix = true, whole = true;
    for (std::size_t iw = 0; iw < nw; ++iw) {
      const RegionPoint& p = r.map.points[ik * nw + iw];
      whole = whole && p.computed;
      if (!p.computed) {
        prefix = false;
        continue;
      }
      EXPECT_TRUE(prefix) << "row " << ik << " point " << iw << " after an unset point";
      ++computed;
      ScaledGains g = s.gains;
      g.omega = p.omega;
      g.kappa = p.kappa;
      const double alpha =
          SpectralAbscissa(InterconnectionMatrix(s.plant, ToPhysical(g), s.compensation.w_c));
      EXPECT_EQ(p.exact_stable, alpha < 0.0) << p.omega << ", " << p.kappa;
      if (p.optimized_certified) {
        EXPECT_TRUE(p.exact_stable);
      }
    }
    rows_whole += whole;
  }
  EXPECT_EQ(r.map.rows_done, rows_whole);
  if (r.termination == Termination::kComplete) {
    EXPECT_EQ(computed, 24);
  }
  std::printf("[region beyond 8 axes] %s: %d of 24 points, %d of 4 rows\n",
              std::string(ToString(r.termination)).c_str(), computed, rows_whole);
}

TEST(RegionMap, HierarchyHoldsAtEveryPointAndThreadsAgree) {
  // {paper} ⊆ {optimized} ⊆ {exact} pointwise (docs/theory.md §7); 1 and 2 threads give the same
  // map (each κ row is independent).
  Scenario s = ParseScenario(R"({"plant": {"B": 1, "T": 0.001}, "gains": {"omega": 1, "kappa": 1},
      "certificate": {"Qc": [[0.01, 0], [0, 0.01]], "Qo": "identity"}})");
  RegionOptions o;
  o.omega = {1e-2, 1e4, 12};
  o.kappa = {0.1, 10.0, 5};
  o.threads = 1;
  const RegionMap a = ComputeRegionMap(s, o);
  o.threads = 2;
  int calls = 0;
  double last = 0.0;
  o.control.progress = [&](double done, double total) {
    ++calls;
    EXPECT_LE(done, total);
    last = done;
  };
  const RegionMap b = ComputeRegionMap(s, o);
  EXPECT_GE(calls, 1);  // throttled to 10 per second, the last row always reported
  EXPECT_EQ(last, 5.0);
  EXPECT_EQ(b.rows_done, 5);
  EXPECT_EQ(b.termination, Termination::kComplete);
  ASSERT_EQ(a.points.size(), 60u);
  int paper = 0, opt = 0, stable = 0;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const RegionPoint& p = a.points[i];
    EXPECT_EQ(p.optimized_certified, b.points[i].optimized_certified);
    EXPECT_EQ(p.spectral_abscissa, b.points[i].spectral_abscissa);
    if (p.paper_certified) {
      EXPECT_TRUE(p.optimized_certified) << p.omega << " " << p.kappa;
    }
    if (p.optimized_certified) {
      EXPECT_TRUE(p.exact_stable) << p.omega << " " << p.kappa;
    }
    paper += p.paper_certified;
    opt += p.optimized_certified;
    stable += p.exact_stable;
  }
  EXPECT_GT(paper, 0);
  EXPECT_GT(opt, paper);
  EXPECT_GT(stable, opt);
}

// The certified map comes from one SDP per κ row (the bandwidth set); the per-point margin
// optimization is an independent construction: its sign agrees at every point, and without
// margins the map is the same with the margins empty.
TEST(RegionMap, OneSdpPerRowAgreesWithThePointMargins) {
  const Scenario s = DefaultScenario();
  RegionOptions o;
  o.omega = {0.1, 1e3, 29};
  o.kappa = {1e-3, 3.0, 7};
  const RegionMap with = ComputeRegionMap(s, o);
  o.margins = false;
  const RegionMap without = ComputeRegionMap(s, o);
  ASSERT_EQ(with.points.size(), without.points.size());
  int certified = 0, margins = 0;
  for (std::size_t i = 0; i < with.points.size(); ++i) {
    const RegionPoint &a = with.points[i], &b = without.points[i];
    EXPECT_EQ(a.optimized_certified, b.optimized_certified) << a.omega << " " << a.kappa;
    EXPECT_FALSE(b.optimized_margin.has_value());
    if (a.optimized_margin) {
      ++margins;
      EXPECT_EQ(*a.optimized_margin > 0.0, a.optimized_certified) << a.omega << " " << a.kappa;
    }
    certified += a.optimized_certified;
  }
  EXPECT_GT(certified, 20);
  EXPECT_GT(margins, certified);
}

TEST(RegionMap, CertifiedOmegaMaxScalesWithOneOverT) {
  // docs/theory.md §3 time scaling carries over to the block-diagonal certificate: A_s(ω, T) is a
  // block-diagonal similarity of ω·A_s(1, ωT), so certified ω_max · T is constant too.
  const Scenario s = DefaultScenario();
  const std::vector<TScalingRow> rows = OmegaMaxVersusT(s, {0.1, 1.0, 10.0});
  ASSERT_EQ(rows.size(), 3u);
  for (const TScalingRow& r : rows) {
    ASSERT_TRUE(r.certified_omega_max && r.exact_omega_max);
    EXPECT_NEAR(*r.certified_omega_max * r.T[0] / (*rows[1].certified_omega_max * rows[1].T[0]),
                1.0, 1e-5);
    EXPECT_NEAR(*r.exact_omega_max * r.T[0] / (*rows[1].exact_omega_max * rows[1].T[0]), 1.0, 1e-8);
    EXPECT_LT(*r.certified_omega_max, *r.exact_omega_max);
  }
}

TEST(RegionMap, BestKappaBeatsTheScanPoints) {
  const Scenario s = DefaultScenario();
  const KappaSearch k = BestKappa(s, 0.01, 1.0);
  ASSERT_TRUE(k.found);
  EXPECT_GE(k.kappa, 0.01);
  EXPECT_LE(k.kappa, 1.0);
  for (double kappa : {0.01, 0.1, 1.0})
    EXPECT_GE(k.certified_omega_max, CertifiedOmegaMax(s, kappa).value_or(0.0) * (1 - 1e-6));
  EXPECT_THROW(BestKappa(s, 1.0, 0.5), std::invalid_argument);
}

TEST(RegionMap, GridValidation) {
  // Messages name the library's fields (the CLI maps them to its flags).
  LogGrid g{0.0, 1.0, 4};
  EXPECT_NE(g.Validate("omega").find("omega.lo = 0"), std::string::npos);
  g = {1.0, 0.5, 4};
  EXPECT_NE(g.Validate("kappa").find("kappa.hi = 0.5"), std::string::npos);
  g = {1.0, 2.0, 0};
  EXPECT_NE(g.Validate("omega").find("omega.count = 0"), std::string::npos);
  g = {1.0, 1.0, 3};
  EXPECT_FALSE(g.Validate("omega").empty());
  // One fresh options object per case (copy-assigning one with a std::function member
  // trips a GCC 12 -Wmaybe-uninitialized false positive).
  auto check = [](auto set, const char* expected) {
    RegionOptions o;
    set(o);
    EXPECT_EQ(o.Validate().rfind(expected, 0), 0u) << o.Validate();
  };
  const RegionOptions defaults;
  EXPECT_TRUE(defaults.Validate().empty());
  check(
      [](RegionOptions& o) {
        o.kappa_search_lo = 2.0;
        o.kappa_search_hi = 1.0;
      },
      "kappa_search = 2:1");
  check([](RegionOptions& o) { o.T_factors = {1.0, -2.0}; }, "T_factors = -2");
  check([](RegionOptions& o) { o.threads = 0; }, "threads = 0");
  // The grids and the κ search lie in the valid ω and κ ranges (model/valid_ranges.h).
  check(
      [](RegionOptions& o) {
        o.omega = {1e-9, 1.0, 4};
      },
      "omega.lo = 1e-09: expected a number in [1e-06");
  check([](RegionOptions& o) { o.kappa = {1e-3, 1e4, 4}; }, "kappa.hi = 10000");
  check([](RegionOptions& o) { o.kappa_search_hi = 1e5; }, "kappa_search.hi = 100000");
  check([](RegionOptions& o) { o.control.max_seconds = 0.0; }, "max_seconds = 0");
  g = {1.0, 100.0, 3};
  EXPECT_TRUE(g.Validate("omega").empty());
  EXPECT_NEAR(g.Points()[1], 10.0, 1e-12);
  RegionOptions o;
  o.threads = 0;
  EXPECT_THROW(ComputeRegionMap(DefaultScenario(), o), std::invalid_argument);
  EXPECT_THROW(Region(DefaultScenario(), o), std::invalid_argument);
}

}  // namespace
// After a time limit the CSV holds the whole κ rows only, the rows rows_done counts: a
// row stopped part way is left out, its computed points too.
TEST(RegionMap, CsvHoldsWholeRowsOnly) {
  RegionMap map;
  map.omega = {1.0, 2.0, 3.0};
  map.kappa = {0.1, 0.2, 0.3};
  map.points.resize(9);
  for (std::size_t k = 0; k < 9; ++k) {
    map.points[k].omega = map.omega[k % 3];
    map.points[k].kappa = map.kappa[k / 3];
  }
  for (std::size_t k : {0, 1, 2, 6, 7}) map.points[k].computed = true;  // row 1 none, row 2 part
  map.rows_done = 1;
  map.termination = Termination::kTimeLimit;
  const std::string csv = RegionCsv(map);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3);  // the header and row 0
  EXPECT_EQ(csv.find("0.3"), std::string::npos) << csv;
}

}  // namespace adrcert
