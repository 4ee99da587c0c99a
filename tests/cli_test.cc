// End-to-end tests of build/bin/adrcert: exit codes, one-line errors, JSON keys.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

struct Result {
  int code = -1;
  std::string out, err;
};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Per-process names: ctest runs the tests of this file in parallel processes.
std::string Dir() { return ::testing::TempDir() + "/adrcert_cli_" + std::to_string(getpid()); }

// Removes this process's scratch files when its tests end.
class RemoveScratchFiles : public ::testing::Environment {
 public:
  void TearDown() override {
    const std::filesystem::path dir = ::testing::TempDir();
    const std::string prefix = "adrcert_cli_" + std::to_string(getpid()) + "_";
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(dir, ec))
      if (e.path().filename().string().rfind(prefix, 0) == 0) std::filesystem::remove(e.path(), ec);
  }
};
::testing::Environment* const kScratch =
    ::testing::AddGlobalTestEnvironment(new RemoveScratchFiles);

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = Dir() + "_" + name;
  std::ofstream(path) << text;
  return path;
}

Result RunCli(const std::string& args) {
  const std::string out = Dir() + "_stdout", err = Dir() + "_stderr";
  const std::string cmd = std::string(ADRCERT_CLI_PATH) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = Slurp(out);
  r.err = Slurp(err);
  return r;
}

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

void ExpectBadInput(const std::string& args, const std::string& needle) {
  const Result r = RunCli(args);
  EXPECT_EQ(r.code, 2) << args << "\nstderr: " << r.err;
  EXPECT_EQ(Lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(Cli, DefaultRunPrintsBandwidthTable) {
  const Result r = RunCli("");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("exact stable set"), std::string::npos);
  EXPECT_NE(r.out.find("(0, 336.12845"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("paper certificate"), std::string::npos);
  EXPECT_TRUE(r.err.empty());
}

TEST(Cli, BandwidthJsonKeys) {
  const Result r = RunCli("bandwidth --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);  // exactly one JSON object
  ASSERT_TRUE(j.is_object());
  ASSERT_EQ(j["exact"]["omega_intervals"].size(), 1u);
  EXPECT_EQ(j["exact"]["omega_intervals"][0][0].get<double>(), 0.0);
  EXPECT_NEAR(j["exact"]["omega_intervals"][0][1].get<double>() / 336.128452535848, 1.0, 1e-9);
  EXPECT_TRUE(j["paper_certificate"]["omega_intervals"].is_array());
  EXPECT_TRUE(j["paper_certificate"]["omega_intervals"].empty());
  EXPECT_EQ(j["omega_range"][0].get<double>(), 1e-4);
  EXPECT_EQ(j["omega_range"][1].get<double>(), 1e6);
  // The optimized certificate reaches (0, ω_c) with ω_c < ω_max (docs/theory.md §7 hierarchy).
  const auto& oc = j["optimized_certificate"]["omega_intervals"];
  ASSERT_EQ(oc.size(), 1u);
  EXPECT_EQ(oc[0][0].get<double>(), 0.0);
  EXPECT_GT(oc[0][1].get<double>(), 10.0);
  EXPECT_LT(oc[0][1].get<double>(), j["exact"]["omega_max"].get<double>());
  EXPECT_NEAR(j["optimized_certificate"]["ratio_to_exact_omega_max"].get<double>(),
              oc[0][1].get<double>() / j["exact"]["omega_max"].get<double>(), 1e-12);
  // Robust sets over the default box (B as given, T ∈ [0, T]; docs/theory.md §11): the exact one
  // reaches the nominal ω_max, the certified one 24.9 rad/s (docs/theory.md's reference figure),
  // above the block-diagonal certificate's end.
  EXPECT_EQ(j["robust"]["box_source"], "default");
  const auto& re = j["robust"]["exact"]["omega_intervals"];
  ASSERT_EQ(re.size(), 1u);
  EXPECT_NEAR(re[0][1].get<double>() / 336.128452535848, 1.0, 1e-8);
  const auto& rc = j["robust"]["certified"]["omega_intervals"];
  ASSERT_EQ(rc.size(), 1u);
  EXPECT_NEAR(rc[0][1].get<double>(), 24.9, 0.05);
  EXPECT_GE(rc[0][1].get<double>(), oc[0][1].get<double>());
}

// A one-axis plant (B, T) at bandwidth gains (ω, κ) as a scenario file.
std::string PlantAt(const std::string& name, const std::string& B, const std::string& T,
                    const std::string& omega, const std::string& kappa) {
  return WriteFile(name, R"({ "plant": { "B": )" + B + R"(, "T": )" + T +
                             R"( }, "gains": { "omega": )" + omega + R"(, "kappa": )" + kappa +
                             R"(, "observer": [3, 3, 1], "controller": [1, 2] } })");
}

// The paper's plant (B = 1, T = 0.1 s) at bandwidth gains (ω, κ).
std::string PaperPlantAt(const std::string& name, const std::string& omega,
                         const std::string& kappa) {
  return PlantAt(name, "1.0", "0.1", omega, kappa);
}

// The CLI's --json --quiet output, parsed; an exit code other than 0 fails the test.
nlohmann::json RunJson(const std::string& args) {
  const Result r = RunCli(args + " --json --quiet");
  EXPECT_EQ(r.code, 0) << args << "\nstderr: " << r.err;
  return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

// κ = 1e-5 (inside the valid range): the controller's pole −κω lies within ~1e-5 of the
// imaginary axis relative to the observer's, and the Lyapunov proofs of VerifyHurwitz are
// undecided over most of ω. Double precision puts the boundary near ωT = 1/(3κ); the
// proofs confirm stability only at scattered points, so the exact set's reported end is a
// point proved stable (5.77 rad/s, the scan interval's midpoint) with no point proved
// unstable above it. The report must say so: the optimized certificate, proved over
// (0, 26.4] (a certified ω is stable), is not reported as 457 % of the exact ω_max.
TEST(Cli, BandwidthSaysWhenTheExactEndIsNotLocated) {
  const std::string path = PaperPlantAt("tiny_kappa.json", "4.0", "1e-5");
  const nlohmann::json j = RunJson("bandwidth " + path);
  // The loop's enclosed matrix cannot be proved this close to the boundary: the exact set
  // is either an interval with its end not located, or none proved with the scan's interval
  // counted undecided — never a located end, and no ratio to it.
  const Result t = RunCli("bandwidth " + path + " --quiet");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(j["optimized_certificate"]["ratio_to_exact_omega_max"].is_null());
  EXPECT_EQ(t.out.find("% of the exact omega_max"), std::string::npos) << t.out;
  if (j["exact"]["ends_verified"].empty()) {
    EXPECT_GE(j["exact"]["undecided"].get<int>(), 1);
    EXPECT_TRUE(j["exact"]["omega_max"].is_null());
    EXPECT_NE(t.out.find("none proved in"), std::string::npos) << t.out;
  } else {
    ASSERT_EQ(j["exact"]["ends_verified"].size(), 1u);
    EXPECT_FALSE(j["exact"]["ends_verified"][0].get<bool>());
    const double exact = j["exact"]["omega_max"].get<double>();
    const double certified = j["optimized_certificate"]["omega_max"].get<double>();
    EXPECT_GT(certified, exact);  // the exact end is a lower bound here, not the boundary
    EXPECT_NE(t.out.find("omega_max >= "), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("the end is not located"), std::string::npos) << t.out;
  }
  // Where the end is located (the default), the ratio is given and a certified set lies
  // inside the stable one.
  const auto d = nlohmann::json::parse(RunCli("bandwidth --json").out);
  EXPECT_TRUE(d["exact"]["ends_verified"][0].get<bool>());
  EXPECT_LT(d["optimized_certificate"]["ratio_to_exact_omega_max"].get<double>(), 1.0);
  EXPECT_NE(RunCli("bandwidth").out.find("      omega_max = 336.128"), std::string::npos);
}

// The robust exact verdict is "not stable" only where the worst point is proved unstable.
// At κ = 1e-5, ω = 0.001 with T = 1e-6 s the search's double-precision α is +4.1e-5 at an
// edge point where VerifyHurwitz is undecided, so the search alone is undecided; the common
// quadratic V that certifies the box (proved on the enclosed vertex matrices) decides it:
// every fixed point of a box the loop depends on multi-affinely is a convex combination of
// its vertices, and a common V over them is one at that point (docs/theory.md §11; decided in
// the library, CertifyVerdicts::robust_exact).
TEST(Cli, CertifyRobustExactIsNotStableOnlyWhereProved) {
  const std::string path = PlantAt("tiny_kappa_low_omega.json", "1.0", "1e-6", "0.001", "1e-5");
  const nlohmann::json j = RunJson("certify " + path);
  const auto& ex = j["robust"]["exact"];
  EXPECT_GE(ex["spectral_abscissa"].get<double>(), 0.0);  // the estimate alone would say unstable
  EXPECT_EQ(ex["worst_verdict"], "undecided");
  ASSERT_TRUE(j["robust"]["certified"]["certified"].get<bool>());
  EXPECT_TRUE(ex["stable"].get<bool>());
  EXPECT_EQ(ex["decided_by"], "robust_certificate");
  const Result t = RunCli("certify " + path + " --quiet");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("exact, fixed parameters: stable (implied by the time-varying certificate "
                       "below; the search alone is undecided, its worst point at an edge"),
            std::string::npos)
      << t.out;
  EXPECT_NE(t.out.find("robust exact stable:       yes (implied by a robust certificate)"),
            std::string::npos)
      << t.out;
}

// The paper plant at κ = 1e-5, ω = 0.001: a common V passes the Cholesky-with-margin test on
// the double-precision vertex matrix, but the decrease it proves there (λ_min ~ 4e-24 beside
// diagonal entries ~ 7e-17) does not survive the rounding of the loop's own matrix (B0⁻¹ and
// T⁻¹ known to ~1e-15): not proved on the enclosed vertex matrices, so not certified, and the
// robust exact verdict, which the search leaves undecided, stays undecided.
TEST(Cli, CertifyDoesNotCountACertificateUnprovedOnTheLoopsOwnMatrix) {
  const std::string path = PaperPlantAt("unproved_robust.json", "0.001", "1e-5");
  const nlohmann::json j = RunJson("certify " + path);
  EXPECT_FALSE(j["robust"]["certified"]["certified"].get<bool>());
  EXPECT_TRUE(j["robust"]["exact"]["stable"].is_null());
  EXPECT_TRUE(j["robust"]["exact"]["decided_by"].is_null());
}

// Without a certificate an undecided search stays undecided: B = 1e-8, T = 10 s, ω = 4,
// κ = 1e-5 (one of the sweep's extreme scenarios) has neither a common V nor a proof.
TEST(Cli, CertifyRobustExactStaysUndecidedWithoutACertificate) {
  const std::string path = PlantAt("undecided_robust.json", "1e-8", "10", "4", "1e-5");
  const nlohmann::json j = RunJson("certify " + path);
  const auto& ex = j["robust"]["exact"];
  ASSERT_FALSE(j["robust"]["certified"]["certified"].get<bool>());
  ASSERT_FALSE(j["robust"]["parameter_dependent"]["certified"].get<bool>());
  EXPECT_EQ(ex["worst_verdict"], "undecided");
  EXPECT_TRUE(ex["stable"].is_null());
  EXPECT_TRUE(ex["decided_by"].is_null());
}

// A stiff loop (T = 1e-6 s beside a controller pole at κω = 1e-8 rad/s, B = 1e-4): the
// vertex's double-precision α is positive (at T = 0, the lag-free loop, whose poles are
// exactly −ω and −κω), the verified common V decays at 1.2e-9 1/s. An eigenvalue bound "at
// most … for any common V" below it would contradict the verified rate: it is withdrawn
// (null) and said why.
TEST(Cli, CertifyWithdrawsADecayBoundTheCertificateContradicts) {
  const std::string path = PlantAt("stiff_robust.json", "1e-4", "1e-6", "0.001", "1e-5");
  const nlohmann::json j = RunJson("certify " + path);
  const auto& c = j["robust"]["certified"];
  ASSERT_TRUE(c["certified"].get<bool>());
  EXPECT_GT(c["decay_rate"].get<double>(), 0.0);
  EXPECT_TRUE(c["decay_upper_bound"].is_null());
  EXPECT_NE(c["note"].get<std::string>().find("no upper bound on the decay rate"),
            std::string::npos);
  EXPECT_TRUE(j["robust"]["exact"]["stable"].get<bool>());
  const Result t = RunCli("certify " + path + " --quiet");
  ASSERT_EQ(t.code, 0) << t.err;
  const std::size_t line = t.out.find("certified, time-varying: yes");
  ASSERT_NE(line, std::string::npos) << t.out;
  EXPECT_EQ(t.out.substr(line, t.out.find('\n', line) - line).find("at most"), std::string::npos)
      << t.out;
}

TEST(Cli, BandwidthKappaOverrideAndRange) {
  const std::string path =
      std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/small_qc.json";
  const Result r =
      RunCli("bandwidth " + path + " --json --kappa 1 --omega-min 1e-3 --omega-max 1e5");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["kappa"].get<double>(), 1.0);
  ASSERT_EQ(j["paper_certificate"]["omega_intervals"].size(), 1u);
  const auto iv = j["paper_certificate"]["omega_intervals"][0];
  EXPECT_GT(iv[0].get<double>(), 1e-3);
  EXPECT_LT(iv[1].get<double>(), j["exact"]["omega_max"].get<double>());
}

TEST(Cli, CertifyJsonKeys) {
  const std::string path =
      std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/small_qc.json";
  const Result r = RunCli("certify " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["exact"]["stable"].get<bool>());
  EXPECT_LT(j["exact"]["spectral_abscissa"].get<double>(), 0.0);
  EXPECT_TRUE(j["paper_certificate"]["certified"].get<bool>());
  EXPECT_GT(j["paper_certificate"]["lambda_min"].get<double>(), 0.0);
  ASSERT_EQ(j["paper_certificate"]["QY1"].size(), 6u);
  EXPECT_EQ(j["paper_certificate"]["QY1"][0].size(), 6u);
  EXPECT_TRUE(j["optimized_certificate"]["certified"].get<bool>());
  EXPECT_GE(j["optimized_certificate"]["margin"].get<double>(),
            j["paper_certificate"]["decay_margin"].get<double>());
  EXPECT_EQ(j["optimized_certificate"]["Pc"].size(), 2u);
  EXPECT_EQ(j["optimized_certificate"]["Po"].size(), 3u);
  // robust.* (docs/json.md): the default box, stable and certified here.
  EXPECT_TRUE(j["robust"]["exact"]["stable"].get<bool>());
  EXPECT_TRUE(j["robust"]["certified"]["certified"].get<bool>());
  EXPECT_GT(j["robust"]["certified"]["decay_rate"].get<double>(), 0.0);
  EXPECT_LE(j["robust"]["certified"]["decay_rate"].get<double>(),
            j["robust"]["certified"]["decay_upper_bound"].get<double>());
  EXPECT_EQ(j["robust"]["certified"]["P"].size(), 6u);
  EXPECT_TRUE(j["robust"]["certified"]["u_decoupled"].get<bool>());
  EXPECT_EQ(j["robust"]["certified"]["vertices"].size(), 1u);
}

TEST(Cli, CertifyRobustWithUncertainty) {
  const std::string path = WriteFile("robust_box.json", R"({
      "plant": {"B": 2, "B_model": 1.8, "T": 0.01},
      "gains": {"omega": 20, "kappa": 0.2},
      "uncertainty": {"B_scale": [0.8, 1.3], "T": [0.002, 0.012]},
      "disturbance": {"friction": {"fc": 0.01, "ft": 100}}})");
  const Result r = RunCli("certify " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& rb = j["robust"];
  EXPECT_EQ(rb["box"]["source"], "uncertainty");
  EXPECT_EQ(rb["box"]["B_reference"][0][0].get<double>(), 1.8);
  ASSERT_TRUE(rb["exact"]["stable"].is_boolean());
  ASSERT_TRUE(rb["certified"]["certified"].is_boolean());
  // 2 (s) x 2 (T) x 2 (friction slope) vertices, full P (T_lo > 0).
  EXPECT_EQ(rb["certified"]["vertices"].size(), 8u);
  EXPECT_FALSE(rb["certified"]["u_decoupled"].get<bool>());
  if (rb["certified"]["certified"].get<bool>()) {
    EXPECT_TRUE(rb["exact"]["stable"].get<bool>());
  }
  const Result t = RunCli("certify " + path);
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("robust (docs/theory.md §11)"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("side by side"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("nan"), std::string::npos);
  std::remove(path.c_str());
}

TEST(Cli, CertifyTextForPhysicalGains) {
  const std::string path =
      std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/table2_gains.json";
  const Result r = RunCli("certify " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("exact closed loop"), std::string::npos);
  EXPECT_NE(r.out.find("omega = 400"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("nan"), std::string::npos);
}

TEST(Cli, BadInputExitsTwoWithOneLine) {
  ExpectBadInput("certify /nonexistent.json", "nonexistent");
  ExpectBadInput("frobnicate", "frobnicate");
  ExpectBadInput("bandwidth --kappa -1", "--kappa = -1");
  // A flag's text that is not of its type: the flag, the text and the type expected.
  ExpectBadInput("bandwidth --kappa abc", "--kappa = abc: expected a number");
  ExpectBadInput("bandwidth --points-per-decade 1.5",
                 "--points-per-decade = 1.5: expected an integer");
  ExpectBadInput("bandwidth --points-per-decade 2147483648",
                 "--points-per-decade = 2147483648: expected an integer within ±2147483647");
  ExpectBadInput("region --threads x", "--threads = x: expected an integer");
  ExpectBadInput("simulate --output-rate 1,2", "--output-rate = 1,2: expected a number");
  // An unknown flag is what is reported, also where the text after it was taken for the
  // scenario file or a flag after it fails to convert.
  ExpectBadInput("bandwidth --frob 1", "not expected: --frob");
  ExpectBadInput("bandwidth --frob --kappa abc", "not expected: --frob");
  ExpectBadInput("certify --bogus --bogus2", "not expected: --bogus --bogus2");
  ExpectBadInput("bandwidth --omega-min 0", "--omega-min = 0");
  ExpectBadInput("bandwidth --omega-min 10 --omega-max 1", "--omega-max = 1");
  ExpectBadInput("bandwidth --points-per-decade 0", "--points-per-decade");
  ExpectBadInput("bandwidth --omega-max 1e200", "--omega-max = 1e+200");
  // --kappa has the range of gains.kappa in a file (model/valid_ranges.h).
  ExpectBadInput("bandwidth --kappa 1e-140",
                 "--kappa = 1e-140: expected a number in [1e-06, 1000]");
  ExpectBadInput("bandwidth --kappa 1e9", "--kappa = 1000000000: expected a number in [1e-06");
  ExpectBadInput("simulate --output-rate 1e-7", "--output-rate = 1e-07: expected a number in");
  ExpectBadInput("certify --bogus", "bogus");
  ExpectBadInput(
      "certify " +
          WriteFile("bad.json",
                    "{\"plant\": {\"B\": 1, \"T\": -1}, \"gains\": {\"omega\": 1, \"kappa\": 1}}"),
      "plant.T = -1: expected a number in [1e-09, 10000] [s]");
  ExpectBadInput("certify " + WriteFile("malformed.json", "{\n\"plant\": }"), "line 2, column");
  ExpectBadInput("bandwidth " + WriteFile("unknown.json",
                                          "{\"plant\": {\"B\": 1, \"T\": 1}, \"gains\": "
                                          "{\"omega\": 1, \"kappa\": 1}, \"x\": 1}"),
                 "unknown key 'x'");
  ExpectBadInput("certify --json " + WriteFile("singular.json",
                                               "{\"plant\": {\"B\": [[1, 2], [2, 4]], \"T\": 1}, "
                                               "\"gains\": {\"omega\": 1, \"kappa\": 1}}"),
                 "plant.B");
}

TEST(Cli, RegionCsvAndJson) {
  const std::string csv = Dir() + "_region.csv";
  const Result r = RunCli(
      "region --omega 0.1:100:5 --kappa 0.01:1:3 --kappa-search 0.01:0.1 --json --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["omega"].size(), 5u);
  ASSERT_EQ(j["kappa"].size(), 3u);
  ASSERT_EQ(j["exact"]["spectral_abscissa"].size(), 3u);
  EXPECT_EQ(j["optimized_certificate"]["margin"][0].size(), 5u);
  EXPECT_TRUE(j["best_kappa"]["found"].get<bool>());
  EXPECT_EQ(j["omega_max_vs_T"].size(), 5u);
  const std::string text = Slurp(csv);
  EXPECT_EQ(Lines(text), 16);  // header + 15 points
  EXPECT_EQ(text.rfind("omega,kappa,spectral_abscissa,", 0), 0u);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

TEST(Cli, RegionBadInput) {
  ExpectBadInput("region --omega 1:2", "--omega = 1:2: expected LO:HI:N");
  ExpectBadInput("region --omega 0:2:3", "--omega lo = 0");
  ExpectBadInput("region --kappa 1:10:0", "--kappa count = 0");
  ExpectBadInput("region --threads 0", "--threads = 0");
  ExpectBadInput("region --kappa-search 2:1", "--kappa-search = 2:1");
  ExpectBadInput("region --omega 0.1:1:2 --kappa 0.1:1:2 --csv /nonexistent/dir/x.csv", "--csv");
}

TEST(Cli, SimulateJsonAndCsv) {
  const std::string path =
      std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/paper_sim/T0.1_w1_wcon.json";
  const std::string csv = Dir() + "_sim.csv";
  const Result r = RunCli("simulate " + path + " --json --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "ok");
  for (const char* k : {"ISE", "ISC", "max_abs_e1", "tail_max_abs_e1"}) {
    ASSERT_EQ(j[k].size(), 1u) << k;
    EXPECT_GT(j[k][0].get<double>(), 0.0) << k;
  }
  EXPECT_GT(j["tail_max_zeta_bar"].get<double>(), 0.0);
  EXPECT_LE(j["tail_max_abs_e1"][0].get<double>(), j["max_abs_e1"][0].get<double>());
  const std::string text = Slurp(csv);
  EXPECT_EQ(text.rfind("t,xd[0],x1[0],x2[0],u[0],v[0],z1[0],z2[0],z3[0],e1[0],e2[0]\n", 0), 0u);
  EXPECT_EQ(Lines(text), 1 + 4001);  // 20 s at 200 Hz, both ends
}

TEST(Cli, SimulateReportsDivergence) {
  const std::string path = WriteFile(
      "unstable.json",
      R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 400, "kappa": 0.01}, "simulation": {"t_final": 5}})");
  const Result r = RunCli("simulate " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "diverged");
  EXPECT_TRUE(j["ISE"].is_null());
  EXPECT_TRUE(j["tail_max_zeta_bar"].is_null());
  EXPECT_GT(j["t_end"].get<double>(), 0.0);
  const std::string sampled =
      WriteFile("unstable_sampled.json",
                R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4000, "kappa": 0.01},
          "simulation": {"t_final": 5, "mode": "sampled", "sample_rate": 100000}})");
  const Result rs = RunCli("simulate " + sampled + " --json");
  ASSERT_EQ(rs.code, 0) << rs.err;
  const auto js = nlohmann::json::parse(rs.out);
  EXPECT_EQ(js["status"], "diverged");
  EXPECT_LT(js["t_end"].get<double>(), 5.0);
}

TEST(Cli, SimulateBadInput) {
  ExpectBadInput(
      "simulate " +
          WriteFile(
              "bad_sim.json",
              R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 1, "kappa": 1}, "simulation": {"substeps": 0}})"),
      "simulation.substeps");
  ExpectBadInput("simulate --csv /nonexistent/dir/x.csv", "--csv");
  ExpectBadInput("simulate --output-rate 0", "--output-rate");
  const std::string csv = Dir() + "_rate.csv";
  const Result r = RunCli("simulate --output-rate 10 --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Lines(Slurp(csv)), 1 + 201);  // default 20 s at 10 Hz
}

TEST(Cli, CrosscheckJson) {
  const std::string path =
      WriteFile("cc.json",
                R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 10, "kappa": 0.5},
          "disturbance": {"q": {"type": "sine", "amplitude": 0.5, "omega": 2}},
          "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}, "simulation": {"t_final": 40}})");
  const Result r = RunCli("crosscheck " + path + " --json --worst-case");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["sound"].get<bool>());
  const double peak = j["predicted"]["peak_e1"][0].get<double>();
  const double tail = j["simulated"]["tail_max_abs_e1"][0].get<double>();
  EXPECT_GE(peak, tail);
  EXPECT_GE(j["predicted"]["ultimate_e1"][0].get<double>(), peak);
  EXPECT_GE(j["predicted"]["ultimate_zeta"].get<double>(),
            j["simulated"]["tail_max_zeta_bar"].get<double>());
  EXPECT_NEAR(j["ratios"]["peak_e1"][0].get<double>(), peak / tail, 1e-12 * peak / tail);
  EXPECT_GE(j["worst_case"]["fraction_of_peak_bound"][0].get<double>(), 0.95);
  // The reported bound is the smallest of its routes (docs/theory.md §8, §12), named per axis.
  const auto& d = j["predicted"]["peak_routes_detail"];
  double best = d["value_e1"][0].get<double>();
  if (!d["derivative_e1"].is_null()) best = std::min(best, d["derivative_e1"][0].get<double>());
  EXPECT_EQ(peak, best);
  ASSERT_EQ(j["predicted"]["peak_routes"].size(), 1u);
  EXPECT_EQ(d["delta_split"]["status"], "not_applicable");  // no friction here
  // A sampled scenario gets the sampled loop's value route (docs/theory.md §10, §12).
  const std::string sampled = WriteFile(
      "cc_sampled.json", R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 10, "kappa": 0.5},
          "disturbance": {"friction": {"fc": 0.2, "ft": 100}},
          "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1},
          "simulation": {"t_final": 20, "mode": "sampled", "sample_rate": 1000}})");
  const Result rs = RunCli("crosscheck " + sampled + " --json");
  ASSERT_EQ(rs.code, 0) << rs.err;
  const auto js = nlohmann::json::parse(rs.out);
  EXPECT_EQ(js["predicted"]["peak_status"], "value_bounded");
  EXPECT_EQ(js["predicted"]["peak_routes"][0], "sampled_value");
  EXPECT_GE(js["predicted"]["peak_e1"][0].get<double>(),
            js["simulated"]["tail_max_abs_e1"][0].get<double>());
  EXPECT_TRUE(js["sound"].get<bool>());
  const Result c = RunCli("certify " + path + " --json");
  ASSERT_EQ(c.code, 0) << c.err;
  const auto cj = nlohmann::json::parse(c.out);
  EXPECT_GT(cj["bounds"]["Lambda_V"].get<double>(), 0.0);
  EXPECT_GT(cj["bounds"]["Gamma_V"].get<double>(), 0.0);
  EXPECT_GT(cj["bounds"]["ultimate_zeta"].get<double>(), 0.0);
  EXPECT_EQ(cj["bounds"]["ultimate_e1"].size(), 1u);
}

TEST(Cli, TuneJsonAndBadInput) {
  const std::string path =
      WriteFile("tune.json",
                R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 5, "kappa": 0.5},
          "disturbance": {"q": {"type": "sine", "amplitude": 0.5, "omega": 2}},
          "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}})");
  const Result r = RunCli("tune " + path + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["found"].get<bool>());
  EXPECT_LE(j["e1_bound"].get<double>(), j["start_e1_bound"].get<double>());
  // Steep friction: the derivative route fails (small gain), the value route of docs/theory.md §12
  // gives tune a finite objective.
  const std::string friction =
      WriteFile("tune_friction.json",
                R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 5, "kappa": 0.5},
          "disturbance": {"friction": {"fc": 0.3, "ft": 1000}},
          "trajectory": {"type": "sine", "amplitude": 0.1, "omega": 1}})");
  const Result rf = RunCli("tune " + friction + " --json");
  ASSERT_EQ(rf.code, 0) << rf.err;
  const auto jf = nlohmann::json::parse(rf.out);
  EXPECT_TRUE(jf["found"].get<bool>());
  EXPECT_GT(jf["e1_bound"].get<double>(), 0.0);
  ExpectBadInput("tune --bound loose", "--bound = loose");
}

TEST(Cli, HelpExitsZero) {
  const Result r = RunCli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("certify"), std::string::npos);
}

// Failed writes are errors (exit 1, one line), and no partial CSV is left behind.
TEST(Cli, WriteFailuresAreReported) {
  const std::string err = Dir() + "_full_stderr";
  int status =
      std::system((std::string(ADRCERT_CLI_PATH) + " bandwidth >/dev/full 2>" + err).c_str());
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 1);
  EXPECT_NE(Slurp(err).find("writing the result to standard output failed"), std::string::npos)
      << Slurp(err);
  const Result r = RunCli("simulate --csv /dev/full");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("writing /dev/full failed"), std::string::npos) << r.err;
  // A run that fails after the CSV was opened (1e7 output rows: refused by validation)
  // leaves neither the file nor its ".partial".
  const std::string csv = Dir() + "_failed.csv";
  std::remove(csv.c_str());
  const Result f = RunCli("simulate --output-rate 1e6 --csv " + csv);
  EXPECT_EQ(f.code, 2) << f.err;
  EXPECT_FALSE(std::filesystem::exists(csv));
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
  // A successful run writes the whole file under its name, nothing else.
  const Result ok = RunCli("simulate --csv " + csv);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(std::filesystem::exists(csv));
  EXPECT_FALSE(std::filesystem::exists(csv + ".partial"));
}

// Work budgets (docs/cli.md "Size limits"): beyond 8 axes the certificate commands run under
// a time budget (120 s unless --max-seconds gives one) and say so; they refuse n > 16.
std::string IdentityAxes(int n) {
  std::string B = "[", T = "[";
  for (int i = 0; i < n; ++i) {
    B += std::string(i ? ", " : "") + "[";
    for (int j = 0; j < n; ++j) B += std::string(j ? ", " : "") + (i == j ? "1" : "0");
    B += "]";
    T += std::string(i ? ", " : "") + "0.1";
  }
  return R"({"plant": {"B": )" + B + "], \"T\": " + T +
         R"(]}, "gains": {"omega": 1, "kappa": 0.1}})";
}

TEST(Cli, AxisBudget) {
  const std::string path = WriteFile("nine.json", IdentityAxes(9));
  // Nine identical decoupled axes: one-axis problems. The default budget (bandwidth), and a
  // given one (certify); whether a run completes within its budget depends on the machine, so
  // a run that does not lists what it cut or did not begin.
  const nlohmann::json b = RunJson("bandwidth " + path);
  EXPECT_EQ(b["budget_seconds"], 120.0);
  EXPECT_EQ(b["budget_default"], true);
  if (b["termination"] == "complete") {
    EXPECT_FALSE(b.at("optimized_certificate").at("omega_intervals").empty());
  } else {
    EXPECT_FALSE(b.at("not_computed").empty() && b.at("cut_short").empty());
  }
  const nlohmann::json c = RunJson("certify " + path + " --max-seconds 2");
  EXPECT_EQ(c["budget_seconds"], 2.0);
  EXPECT_EQ(c["budget_default"], false);
  if (c["termination"] == "complete") {
    EXPECT_EQ(c.at("optimized_certificate").at("status"), "certified");
  } else {
    EXPECT_EQ(c["termination"], "time_limit");
    EXPECT_FALSE(c.at("not_computed").empty() && c.at("cut_short").empty());
  }
  const Result t = RunCli("bandwidth " + path);
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("time budget: 120 s (the default beyond 8 axes; --max-seconds sets it)"),
            std::string::npos)
      << t.out;
  // region beyond 8 axes: the same default budget, and its grid of nine identical decoupled
  // axes is the one-axis grid (same ω and κ points, same verdicts).
  const nlohmann::json g9 = RunJson("region " + path + " --omega 1:100:4 --kappa 0.01:1:3");
  EXPECT_EQ(g9["budget_seconds"], 120.0);
  EXPECT_EQ(g9["budget_default"], true);
  const std::string path1 = WriteFile("one.json", IdentityAxes(1));
  const nlohmann::json g1 = RunJson("region " + path1 + " --omega 1:100:4 --kappa 0.01:1:3");
  EXPECT_EQ(g1["budget_default"], false);
  EXPECT_TRUE(g1["budget_seconds"].is_null());
  if (g9["status"] == "complete") {
    EXPECT_EQ(g9["optimized_certificate"]["certified"], g1["optimized_certificate"]["certified"]);
    const nlohmann::json &a9 = g9["exact"]["spectral_abscissa"],
                         &a1 = g1["exact"]["spectral_abscissa"];
    ASSERT_EQ(a9.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t w = 0; w < 4; ++w)
        // A 9-fold eigenvalue of the 54×54 loop, computed in double precision: 1e-6 relative.
        EXPECT_NEAR(a9[k][w].get<double>(), a1[k][w].get<double>(),
                    1e-6 * std::abs(a1[k][w].get<double>()));
  } else {
    EXPECT_EQ(g9["status"], "time_limit");
  }
  // tune and crosscheck beyond 8 axes: a given budget, what was computed within it.
  const nlohmann::json t9 = RunJson("tune " + path + " --max-seconds 3");
  EXPECT_EQ(t9["budget_seconds"], 3.0);
  EXPECT_EQ(t9["budget_default"], false);
  EXPECT_TRUE(t9["status"] == "complete" || t9["status"] == "time_limit") << t9["status"];
  const nlohmann::json x9 = RunJson("crosscheck " + path + " --max-seconds 20");
  EXPECT_EQ(x9["budget_seconds"], 20.0);
  EXPECT_EQ(x9["budget_default"], false);
  if (x9["termination"] == "complete") {
    EXPECT_EQ(x9["simulated"]["status"], "ok");
    EXPECT_NE(x9["soundness"], "bound_failed");
  } else {
    EXPECT_EQ(x9["termination"], "time_limit");
  }
  const std::string path17 = WriteFile("seventeen.json", IdentityAxes(17));
  for (const char* cmd : {"certify", "bandwidth", "region", "tune", "crosscheck"})
    ExpectBadInput(std::string(cmd) + " " + path17,
                   std::string("plant.B = a 17x17 matrix: expected at most 16 axes for ") + cmd);
  const Result r = RunCli("simulate " + path + " --json");
  EXPECT_EQ(r.code, 0) << r.err;
}

// Six coupled axes (B = M⁻¹ of an inertia, distinct lags, alike gains): bandwidth answers, its
// robust sets proved through the modal split (docs/theory.md §11) — the robust exact set is
// the nominal one, proved by the ωT scaling.
TEST(Cli, SixCoupledAxes) {
  const std::string path = WriteFile("six.json", R"({"plant": {"B": [
      [1.05, -0.21, 0.08, 0.0, 0.03, -0.1], [-0.21, 0.9, 0.12, -0.05, 0.0, 0.02],
      [0.08, 0.12, 1.2, 0.1, -0.07, 0.0], [0.0, -0.05, 0.1, 0.7, 0.15, 0.04],
      [0.03, 0.0, -0.07, 0.15, 0.95, -0.11], [-0.1, 0.02, 0.0, 0.04, -0.11, 1.1]],
      "T": [0.05, 0.06, 0.07, 0.08, 0.09, 0.1]}, "gains": {"omega": 1, "kappa": 0.05}})");
  const Result r = RunCli("bandwidth --quiet --json " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["robust"]["exact"]["omega_max"], j["exact"]["omega_max"]);
  EXPECT_EQ(j["robust"]["exact"]["decided_by"], "omega_T_scaling");
  EXPECT_EQ(j["robust"]["exact"]["interior_proved"][0], true);
  EXPECT_EQ(j["robust"]["certified"]["omega_intervals"].size(), 1u);
  EXPECT_EQ(j["robust"]["certified"]["interior_proved"][0], true);
}

}  // namespace

namespace {
// certify --json sampled.robust.exact (docs/json.md): the sampled loop at every fixed plant of
// the uncertainty box. The paper's plant at ω = 4, κ = 0.1 is stable up to T ≈ 0.9 s
// (ωT = 3.627, docs/results.md), so a box of lags around 0.1 s is proved, one reaching 10 s
// is refuted at a point, a zero-width box answers as the nominal loop, and without a box
// the verdict is not applicable.
TEST(Cli, SampledRobustBox) {
  const std::string base = R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.1},
      "simulation": {"mode": "sampled", "sample_rate": 100})";
  const auto run = [&](const std::string& name, const std::string& box) {
    const Result r = RunCli("certify --json " + WriteFile(name, base + box + "}"));
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out)["sampled"];
  };
  nlohmann::json j = run("box.json", R"(, "uncertainty": {"B_scale": [0.9, 1.1], "T": [0.08, 0.12]})");
  EXPECT_EQ(j["robust"]["exact"]["stable"], true);
  EXPECT_EQ(j["robust"]["exact"]["decided_by"], "stein_covering");
  EXPECT_EQ(j["robust"]["exact"]["uncovered_share"], 0.0);
  EXPECT_EQ(j["robust"]["exact"]["parameters"], 2);
  // One V for the plant switching inside the box: certified, its decay below 1.
  EXPECT_EQ(j["robust"]["certified"]["certified"], true);
  EXPECT_EQ(j["robust"]["certified"]["status"], "certified");
  EXPECT_EQ(j["robust"]["certified"]["decided_by"], "common_stein_covering");
  EXPECT_LT(j["robust"]["certified"]["decay_per_sample"].get<double>(), 1.0);
  EXPECT_GT(j["robust"]["certified"]["margin"].get<double>(), 0.0);
  EXPECT_EQ(j["robust"]["certified"]["P"].size(), 6u);
  // A plant friction slope (fc·ft = 0.5 1/s) is a parameter of the box: proved, its worst
  // point carries its slope; the certificate does not cover slopes (not_applicable).
  j = run("friction.json", R"(, "uncertainty": {"B_scale": [0.9, 1.1], "T": [0.08, 0.12]},
      "disturbance": {"friction": {"fc": 0.05, "ft": 10}})");
  EXPECT_EQ(j["robust"]["exact"]["stable"], true) << j["robust"]["exact"].dump();
  EXPECT_EQ(j["robust"]["exact"]["parameters"], 3);
  EXPECT_EQ(j["robust"]["exact"]["worst_point"]["friction_slope"].size(), 1u);
  EXPECT_LE(j["robust"]["exact"]["worst_point"]["friction_slope"][0].get<double>(), 0.5);
  EXPECT_EQ(j["robust"]["certified"]["status"], "not_applicable");
  j = run("wide.json", R"(, "uncertainty": {"B_scale": [0.9, 1.1], "T": [0.08, 10]})");
  EXPECT_EQ(j["robust"]["exact"]["stable"], false);
  EXPECT_EQ(j["robust"]["exact"]["decided_by"], "point_unstable");
  EXPECT_GT(j["robust"]["exact"]["worst_point"]["spectral_radius"].get<double>(), 1.0);
  // An unstable plant in the box (its centre T = 5 s among them): never certified.
  EXPECT_EQ(j["robust"]["certified"]["certified"], false);
  EXPECT_EQ(j["robust"]["certified"]["status"], "centre_not_certified");
  j = run("zero.json", R"(, "uncertainty": {"B_scale": [1, 1], "T": [0.1, 0.1]})");
  EXPECT_EQ(j["robust"]["exact"]["stable"], j["stable"]);
  EXPECT_EQ(j["robust"]["exact"]["parameters"], 0);
  EXPECT_EQ(j["robust"]["certified"]["certified"], j["stein_certificate"]["certified"]);
  // The same question, the same answer: the nominal certificate is the one-plant search's.
  EXPECT_EQ(j["stein_certificate"]["method"], "decay_sdp");
  EXPECT_NEAR(j["stein_certificate"]["margin"].get<double>(),
              j["robust"]["certified"]["margin"].get<double>(),
              1e-9 * j["robust"]["certified"]["margin"].get<double>());
  j = run("none.json", "");
  EXPECT_EQ(j["robust"]["exact"]["verdict"], "not_applicable");
  EXPECT_TRUE(j["robust"]["exact"]["stable"].is_null());
  EXPECT_EQ(j["robust"]["certified"]["status"], "not_applicable");
}

// bandwidth's sampled robust set (docs/json.md): inside the nominal sampled set, its first
// end proved and bracketed to 2 %; absent (applicable false) without a box.
TEST(Cli, SampledRobustBandwidth) {
  const std::string base = R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.1},
      "simulation": {"mode": "sampled", "sample_rate": 100})";
  Result r = RunCli("bandwidth --json " +
                    WriteFile("bw_box.json", base + R"(, "uncertainty": {"B_scale": [0.9, 1.1],
                        "T": [0.08, 0.12]}})"));
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out)["sampled"];
  const nlohmann::json& sr = j["robust"];
  EXPECT_EQ(sr["applicable"], true);
  const double nominal = j["omega_max"].get<double>();
  const double exact = sr["exact"]["omega_max"].get<double>();
  EXPECT_LE(exact, nominal);
  EXPECT_EQ(sr["exact"]["ends_verified"][0], true);
  EXPECT_LE(sr["exact"]["end_brackets"][0].get<double>(), 0.02);
  EXPECT_EQ(sr["exact"]["interior_proved"][0], false);
  // certify at the set's proved end says what bandwidth said there: proved at every plant.
  nlohmann::json sc = nlohmann::json::parse(base + R"(, "uncertainty": {"B_scale": [0.9, 1.1],
      "T": [0.08, 0.12]}})");
  sc["gains"]["omega"] = exact;
  r = RunCli("certify --json " + WriteFile("bw_top.json", sc.dump()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["sampled"]["robust"]["exact"]["stable"], true);
  // The certified set: inside the exact one, its ends certified points (not bracketed by a
  // refutation: ends_verified false), and certify at its ω_max certifies too.
  const nlohmann::json& cs = sr["certified"];
  EXPECT_EQ(cs["decided_by"], "common_stein_covering");
  ASSERT_TRUE(cs["omega_max"].is_number()) << cs.dump();
  const double certified = cs["omega_max"].get<double>();
  EXPECT_LE(certified, exact);
  EXPECT_GT(certified, 0.5 * exact);  // 18.4 of 24.8 rad/s here
  EXPECT_EQ(cs["ends_verified"][0], false);
  EXPECT_EQ(cs["interior_proved"][0], false);
  EXPECT_NEAR(cs["ratio_to_sampled_robust_exact_omega_max"].get<double>(), certified / exact,
              1e-12);
  sc["gains"]["omega"] = certified;
  r = RunCli("certify --json " + WriteFile("bw_cert.json", sc.dump()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["sampled"]["robust"]["certified"]["certified"], true);
  r = RunCli("bandwidth --json " + WriteFile("bw_nobox.json", base + "}"));
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out)["sampled"]["robust"];
  EXPECT_EQ(j["applicable"], false);
  EXPECT_TRUE(j["exact"]["omega_intervals"].is_null());
  EXPECT_TRUE(j["certified"]["omega_intervals"].is_null());
}

// region --sampled-robust (docs/cli.md): per point the sampled loop's verdict for the whole
// box; a point where the nominal sampled loop is unstable is never proved, a proved point is
// proved by certify too, and the CSV column agrees with the JSON grid. Without a box: exit 2
// naming the flag.
TEST(Cli, RegionSampledRobust) {
  const std::string path = WriteFile("region_box.json",
                                     R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.1},
      "simulation": {"mode": "sampled", "sample_rate": 100},
      "uncertainty": {"B_scale": [0.9, 1.1], "T": [0.08, 0.12]}})");
  const std::string csv = Dir() + "_region_box.csv";
  Result r = RunCli("region --json --no-margins --sampled-robust --omega 1:60:6 --kappa 0.1:0.1:1 "
                    "--csv " + csv + " " + path);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const nlohmann::json& robust = j["sampled"]["robust_exact"][0];
  const nlohmann::json& rho = j["sampled"]["spectral_radius"][0];
  ASSERT_EQ(robust.size(), 6u);
  int proved = 0, refuted = 0;
  for (std::size_t i = 0; i < robust.size(); ++i) {
    if (rho[i].get<double>() >= 1.0) {
      EXPECT_NE(robust[i], "proved") << i;
    }
    proved += robust[i] == "proved";
    refuted += robust[i] == "refuted";
  }
  EXPECT_GE(proved, 3);   // ω = 1 … 11.7: inside bandwidth's sampled.robust.exact (24.8)
  EXPECT_GE(refuted, 1);  // ω = 60: the nominal sampled loop is unstable
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_NE(line.find(",sampled_robust_exact"), std::string::npos) << line;
  for (std::size_t i = 0; i < robust.size() && std::getline(in, line); ++i)
    EXPECT_EQ(line.substr(line.rfind(',') + 1), robust[i].get<std::string>()) << line;
  nlohmann::json sc = nlohmann::json::parse(Slurp(path));
  sc["gains"]["omega"] = j["omega"][0];
  r = RunCli("certify --json " + WriteFile("region_box_point.json", sc.dump()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["sampled"]["robust"]["exact"]["stable"], true);
  r = RunCli("region --sampled-robust --omega 1:2:2 --kappa 0.1:0.1:1 " +
             WriteFile("region_nobox.json",
                       R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.1}})"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--sampled-robust"), std::string::npos) << r.err;
}

TEST(Cli, SampledLoopKeysInSampledModeOnly) {
  // docs/json.md: certify --json sampled.{stable, spectral_radius} and bandwidth --json
  // sampled.omega_intervals are present when simulation.mode is "sampled", absent otherwise.
  const std::string base = R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.1})";
  const std::string sampled = WriteFile(
      "sampled.json", base + R"(, "simulation": {"mode": "sampled", "sample_rate": 100}})");
  const std::string continuous = WriteFile("continuous.json", base + "}");
  Result r = RunCli("certify --json " + sampled);
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["sampled"]["stable"], true);
  EXPECT_EQ(j["sampled"]["verdict"], "stable");
  EXPECT_LT(j["sampled"]["spectral_radius"].get<double>(), 1.0);
  EXPECT_EQ(j["sampled"]["max_sample_period_status"], "found");
  // The scenario's period (0.01 s) lies below the largest stable period.
  EXPECT_GT(j["sampled"]["max_sample_period"].get<double>(), 0.01);
  EXPECT_EQ(j["sampled"]["stein_certificate"]["certified"], true);
  r = RunCli("bandwidth --json " + sampled);
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["sampled"]["omega_intervals"].is_array());
  // Sampling only removes stable ω here: the sampled ω_max is below the continuous one.
  EXPECT_LT(j["sampled"]["omega_max"].get<double>(), j["exact"]["omega_max"].get<double>());
  EXPECT_NE(RunCli("bandwidth " + sampled).out.find("sampled stable set"), std::string::npos);
  for (const char* cmd : {"certify --json ", "bandwidth --json "}) {
    r = RunCli(cmd + continuous);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(nlohmann::json::parse(r.out).contains("sampled")) << cmd;
  }
}
// --csv is written to a temporary file of its own and renamed into place: 4 runs started at
// once on one path each exit 0 and leave one complete file (the header, every row of one
// run, a final newline) and no temporary; a symlink is followed (the link stays); the
// scenario file itself is refused and left intact; an interrupted run leaves nothing.
TEST(Cli, CsvOutputIsNeverCorrupted) {
  const std::string scenario = WriteFile("csv_concurrent.json", R"({
      "plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.5},
      "simulation": {"t_final": 2, "output_rate": 2000}})");
  const std::string out = Dir() + "_concurrent.csv";
  const std::string run = std::string(ADRCERT_CLI_PATH) + " simulate " + scenario + " --csv " +
                          out + " --quiet >/dev/null 2>&1";
  std::string all;
  for (int k = 0; k < 4; ++k) all += "(" + run + "; echo $? >> " + out + ".rc) & ";
  ASSERT_EQ(std::system((all + "wait").c_str()), 0);
  EXPECT_EQ(Slurp(out + ".rc"), "0\n0\n0\n0\n");
  const std::string csv = Slurp(out);
  const long lines = std::count(csv.begin(), csv.end(), '\n');
  EXPECT_EQ(lines, 1 + 4001) << "header and 2 s at 2 kHz";  // rows at 0, 0.5 ms, ..., 2 s
  EXPECT_EQ(csv.back(), '\n');
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path()))
    EXPECT_EQ(e.path().string().find(out + ".partial"), std::string::npos) << e.path();
  // A symlink: its target is written, the link stays a link.
  const std::string target = Dir() + "_csv_target.csv", link = Dir() + "_csv_link.csv";
  std::filesystem::remove(link);
  std::filesystem::create_symlink(target, link);
  ASSERT_EQ(RunCli("simulate " + scenario + " --csv " + link + " --quiet").code, 0);
  EXPECT_TRUE(std::filesystem::is_symlink(link));
  EXPECT_EQ(Slurp(target), csv);
  // The scenario itself: refused before the run, the file unchanged.
  const std::string before = Slurp(scenario);
  const Result self = RunCli("simulate " + scenario + " --csv " + scenario + " --quiet");
  EXPECT_EQ(self.code, 2);
  EXPECT_NE(self.err.find("the scenario file itself"), std::string::npos) << self.err;
  EXPECT_EQ(Slurp(scenario), before);
  // SIGINT mid-run: no file, no temporary.
  const std::string slow = WriteFile("csv_slow.json", R"({
      "plant": {"B": 1, "T": 0.1}, "gains": {"omega": 4, "kappa": 0.5},
      "simulation": {"t_final": 200, "output_rate": 20000}})");
  const std::string interrupted = Dir() + "_interrupted.csv";
  const int status =
      std::system(("timeout -s INT 0.3 " + std::string(ADRCERT_CLI_PATH) + " simulate " + slow +
                   " --csv " + interrupted + " --quiet >/dev/null 2>&1")
                      .c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 124) << "the run was interrupted, not refused or finished";
  EXPECT_FALSE(std::filesystem::exists(interrupted));
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(out).parent_path()))
    EXPECT_EQ(e.path().string().find(interrupted + ".partial"), std::string::npos) << e.path();
  for (const std::string& f : {out, out + ".rc", target, link})
    std::filesystem::remove(f);
}

}  // namespace

// One answer per question: on coupled axes with B_model = B and one common lag, wherever
// `bandwidth`'s robust certified set says certified, `certify` at that ω certifies too
// (the three disagreements of a 30-plant sweep, at 0.3, 0.9 and 0.999 of the set's end;
// `certify` had said not_found there).
TEST(Cli, CertifyCertifiesWhereTheRobustCertifiedSetSays) {
  const char* cases[] = {
      R"({"plant":{"B":[[0.11429058523579423,-0.0687546912437893],[0.8867134339966274,1.9858621862206574]],"T":[0.5043145233659444,0.5043145233659444]},"gains":{"omega":1,"kappa":0.006067571624221979}})",
      R"({"plant":{"B":[[0.4281404011988965,-0.03756322752627228],[0.4093382682818185,0.1300175143642769]],"T":[0.8419740167864858,0.8419740167864858]},"gains":{"omega":1,"kappa":0.003607147555638991}})",
      R"({"plant":{"B":[[1.2310850976844263,-0.37509926131418614],[-0.3664000286732456,0.2264412538585184]],"T":[0.0017162821934073131,0.0017162821934073131]},"gains":{"omega":1,"kappa":0.007450237398309594}})"};
  int checked = 0;
  for (const char* text : cases) {
    nlohmann::json s = nlohmann::json::parse(text);
    const std::string path = WriteFile("one_answer.json", s.dump());
    const nlohmann::json b = RunJson("bandwidth " + path);
    const auto& iv = b["robust"]["certified"]["omega_intervals"];
    ASSERT_FALSE(iv.empty());
    const double hi = iv[0][1].get<double>();
    for (const double f : {0.3, 0.9, 0.999}) {
      s["gains"]["omega"] = f * hi;
      const std::string p = WriteFile("one_answer_at.json", s.dump());
      EXPECT_EQ(RunJson("certify " + p)["robust"]["certified"]["status"], "certified")
          << text << " at " << f << " x " << hi;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 9);
}
