#include "adrcert/model/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"

namespace adrcert {
namespace {

// The full example of docs/json.md "Scenario file".
const char* kInterfacesExample = R"({
  "plant":   { "B": [[1.0]], "T": [0.1], "B_model": [[1.0]] },
  "gains":   { "omega": 4.0, "kappa": 0.01, "observer": [3, 3, 1], "controller": [1, 2] },
  "certificate": { "Qc": "identity", "Qo": "identity" },
  "compensation": { "w_c": true, "h_u": "none" },
  "disturbance": { "friction": { "fc": [0.5], "ft": 1000 },
                   "q": { "type": "sine", "amplitude": [0.1], "omega": [2.0] } },
  "bounds": { "h1a": 0, "h1b": 0, "h2a": 0, "h2b": 0,
              "qz1": 0, "qz2": 0, "qu": 0, "qt": 0 },
  "trajectory": { "type": "sine", "amplitude": [1.0], "omega": [10.0] },
  "simulation": { "t_final": 20.0, "mode": "continuous",
                  "initial": { "x1": [0], "x2": [0], "u": [0], "z1": [0], "z2": [0], "z3": [0] } }
})";

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenario(text, "s.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// One check per validation path: the message names the field (and the value).
void ExpectError(const std::string& text, const std::string& needle) {
  const std::string msg = ErrorOf(text);
  ASSERT_FALSE(msg.empty()) << "accepted: " << text;
  EXPECT_NE(msg.find(needle), std::string::npos) << "message: " << msg;
  EXPECT_EQ(msg.rfind("s.json: ", 0), 0u) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

const std::string kPlant = R"("plant": {"B": 1, "T": 0.1})";
const std::string kGains = R"("gains": {"omega": 1, "kappa": 0.01})";
std::string With(const std::string& extra) { return "{" + kPlant + ", " + kGains + extra + "}"; }

TEST(Scenario, ParsesTheInterfacesExample) {
  const Scenario s = ParseScenario(kInterfacesExample, "example");
  EXPECT_EQ(s.n(), 1);
  EXPECT_EQ(s.gains_form, GainsForm::kScaled);
  EXPECT_DOUBLE_EQ(s.gains.omega, 4.0);
  EXPECT_DOUBLE_EQ(s.gains.kappa, 0.01);
  EXPECT_DOUBLE_EQ(s.physical().K3[0], 64.0);               // K̄3 ω³ = 1·4³
  EXPECT_DOUBLE_EQ(s.physical().Kp[0], 1.0 * 0.04 * 0.04);  // K̄p (κω)²
  ASSERT_TRUE(s.disturbance.friction.has_value());
  EXPECT_DOUBLE_EQ(s.disturbance.friction->ft, 1000.0);
  ASSERT_TRUE(s.disturbance.q.has_value());
  EXPECT_DOUBLE_EQ(s.disturbance.q->components.at(0).omega[0], 2.0);
  EXPECT_DOUBLE_EQ(s.compensation.fc[0], 0.5);  // defaults to the friction model's
  EXPECT_EQ(s.compensation.w_c, DisturbanceCompensation::kObserver);
  EXPECT_TRUE(s.weights.Qc.isIdentity(0.0));
  EXPECT_EQ(s.simulation.mode, SimulationSettings::Mode::kContinuous);
}

TEST(Scenario, DefaultsAndBroadcasting) {
  const Scenario s = ParseScenario(R"({"plant": {"B": [[2, 0.1], [0, 3]], "T": 0.01},
      "gains": {"omega": 10, "kappa": 0.5, "observer": [3, [3, 4], 1]}})");
  EXPECT_EQ(s.n(), 2);
  EXPECT_DOUBLE_EQ(s.plant.T[1], 0.01);
  EXPECT_TRUE(s.plant.model_matches());
  EXPECT_DOUBLE_EQ(s.gains.k2[1], 4.0);
  EXPECT_DOUBLE_EQ(s.gains.kd[0], 2.0);  // default controller (1, 2)
  EXPECT_EQ(s.weights.Qo.rows(), 6);
  EXPECT_EQ(s.trajectory.n(), 2);
  EXPECT_DOUBLE_EQ(s.trajectory.axes()[1].omega, 10.0);
  EXPECT_DOUBLE_EQ(s.simulation.t_final, 20.0);
  EXPECT_EQ(s.compensation.h_u, HuDesign::kNone);
}

TEST(Scenario, PhysicalGainsAndConversions) {
  // Paper Table 2 (horizontal axis, vertical axis).
  const Scenario s = ParseScenario(R"({"plant": {"B": [[0.2, 0], [0, 0.0333333333333]], "T": 0.001},
      "gains": {"Kp": [225, 225], "Kd": [24, 24], "K1": [1200, 240], "K2": [5.7e5, 2.28e4],
                "K3": [1e8, 0.8e6]}})");
  EXPECT_EQ(s.gains_form, GainsForm::kPhysical);
  // Default scaling ω = max K1/3 = 400, κ = (max Kd / 2)/ω = 0.03.
  EXPECT_DOUBLE_EQ(s.gains.omega, 400.0);
  EXPECT_DOUBLE_EQ(s.gains.kappa, 0.03);
  EXPECT_DOUBLE_EQ(s.gains.k1[0], 3.0);
  EXPECT_DOUBLE_EQ(s.gains.kd[0], 2.0);
  const PhysicalGains back = ToPhysical(s.gains);
  EXPECT_NEAR(back.K3[0], 1e8, 1e-6);
  EXPECT_NEAR(back.K2[1], 2.28e4, 1e-9);
  EXPECT_NEAR(back.Kp[1], 225, 1e-12);
  // An explicit scaling choice is honoured.
  const Scenario t = ParseScenario(R"({"plant": {"B": 1, "T": 0.001},
      "gains": {"Kp": 225, "Kd": 24, "K1": 1200, "K2": 5.7e5, "K3": 1e8, "omega": 100, "kappa": 0.5}})");
  EXPECT_DOUBLE_EQ(t.gains.omega, 100.0);
  EXPECT_DOUBLE_EQ(t.gains.k1[0], 12.0);
  EXPECT_DOUBLE_EQ(t.gains.kp[0], 225.0 / 2500.0);
}

TEST(Scenario, RoundTripScaledPhysical) {
  ScaledGains g = BandwidthGains(2, 7.0, 0.2);
  g.k2[1] = 4.5;
  const ScaledGains h = ToScaled(ToPhysical(g), g.omega, g.kappa);
  EXPECT_TRUE(h.k1.isApprox(g.k1, 1e-15));
  EXPECT_TRUE(h.k2.isApprox(g.k2, 1e-15));
  EXPECT_TRUE(h.k3.isApprox(g.k3, 1e-15));
  EXPECT_TRUE(h.kp.isApprox(g.kp, 1e-15));
  EXPECT_TRUE(h.kd.isApprox(g.kd, 1e-15));
  const ScalingChoice c = DefaultScaling(ToPhysical(BandwidthGains(1, 7.0, 0.2)));
  EXPECT_NEAR(c.omega, 7.0, 1e-14);
  EXPECT_NEAR(c.kappa, 0.2, 1e-14);
  EXPECT_THROW(ToScaled(ToPhysical(g), -1.0, 1.0), std::invalid_argument);
}

TEST(Scenario, MalformedJsonHasLineAndColumn) {
  ExpectError("{\n  \"plant\": {\"B\": 1,, }\n}", "line 2, column");
  ExpectError("", "malformed JSON");
  ExpectError("[1, 2]", "<top level> = [1,2]: expected a JSON object");
}

TEST(Scenario, UnknownKeys) {
  ExpectError(With(R"(, "plnt": {})"), "unknown key 'plnt'");
  ExpectError(R"({"plant": {"B": 1, "T": 0.1, "Tau": 1}, )" + kGains + "}",
              "unknown key 'plant.Tau'");
  ExpectError(With(R"(, "simulation": {"initial": {"x3": [0]}})"),
              "unknown key 'simulation.initial.x3'");
  ExpectError(With(R"(, "disturbance": {"friction": {"fc": 1, "fs": 2}})"),
              "unknown key 'disturbance.friction.fs'");
}

TEST(Scenario, PlantValidation) {
  ExpectError(R"({"plant": {"T": 0.1}, )" + kGains + "}", "plant.B = missing");
  ExpectError(R"({"plant": {"B": 1}, )" + kGains + "}", "plant.T = missing");
  ExpectError(R"({"plant": {"B": 1, "T": -0.1}, )" + kGains + "}",
              "plant.T = -0.1: expected a number in [1e-09, 10000] [s]");
  ExpectError(R"({"plant": {"B": 1, "T": 0}, )" + kGains + "}",
              "plant.T = 0: expected a number in [1e-09");
  ExpectError(R"({"plant": {"B": 0, "T": 0.1}, )" + kGains + "}", "plant.B = a matrix of norm 0");
  ExpectError(R"({"plant": {"B": [[1, 0], [0, 1e-13]], "T": 0.1}, )" + kGains + "}",
              "condition number");
  ExpectError(R"({"plant": {"B": [[1, 0], [0, 1]], "T": [0.1, 0.1, 0.1]}, )" + kGains + "}",
              "plant.T = an array of length 3: expected length 2");
  ExpectError(R"({"plant": {"B": [[1, 0], [0]], "T": 0.1}, )" + kGains + "}", "plant.B[1]");
  ExpectError(R"({"plant": {"B": 1, "T": 0.1, "B_model": [[1, 0], [0, 1]]}, )" + kGains + "}",
              "plant.B_model");
  ExpectError(R"({"plant": {"B": 1, "T": 0.1, "B_model": 0}, )" + kGains + "}", "plant.B_model");
  ExpectError(R"({"plant": {"B": "one", "T": 0.1}, )" + kGains + "}", "plant.B");
  ExpectError(R"({"plant": {"B": 1, "T": true}, )" + kGains + "}", "plant.T");
  ExpectError(R"({)" + kGains + "}", "plant = missing");
}

TEST(Scenario, GainsValidation) {
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 0, "kappa": 0.01}})", "gains.omega = 0");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": -2}})", "gains.kappa = -2");
  ExpectError("{" + kPlant + R"(, "gains": {"kappa": 0.1}})", "gains.omega = missing");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1}})", "gains.kappa = missing");
  // K̄1 K̄2 = 1 < K̄3 = 2: not Hurwitz (Routh).
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": 1, "observer": [1, 1, 2]}})",
              "K1*K2 > K3");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": 1, "observer": [3, -3, 1]}})",
              "gains.observer[1][0] = -3");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": 1, "controller": [1, 0]}})",
              "gains.controller[1][0] = 0");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": 1, "controller": [1]}})",
              "gains.controller");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1, "kappa": 1, "observer": [3, [3, 3], 1]}})",
              "gains.observer[1] = an array of length 2: expected length 1");
  ExpectError("{" + kPlant + R"(, "gains": {"Kp": 1, "Kd": 2, "K1": 3, "K2": 3}})",
              "gains.K3 = missing");
  ExpectError("{" + kPlant + R"(, "gains": {"Kp": 1, "Kd": 2, "K1": 3, "K2": 3, "K3": 10}})",
              "K1*K2 > K3");
  ExpectError("{" + kPlant + R"(, "gains": {"Kp": -1, "Kd": 2, "K1": 3, "K2": 3, "K3": 1}})",
              "gains.Kp[0] = -1");
  ExpectError(
      "{" + kPlant +
          R"(, "gains": {"Kp": 1, "Kd": 2, "K1": 3, "K2": 3, "K3": 1, "observer": [3, 3, 1]}})",
      "not both");
  ExpectError("{" + kPlant + "}", "gains = missing");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1e200, "kappa": 0.01}})",
              "gains.omega = 1e+200: expected a number in [1e-06, 1000000000] [rad/s]");
  ExpectError("{" + kPlant + R"(, "gains": {"omega": 1e-200, "kappa": 0.01}})",
              "gains.omega = 1e-200");
}

TEST(Scenario, CertificateAndOtherSections) {
  ExpectError(With(R"(, "certificate": {"Qc": "eye"})"), "certificate.Qc = \"eye\"");
  ExpectError(With(R"(, "certificate": {"Qc": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]})"),
              "certificate.Qc");
  ExpectError(With(R"(, "certificate": {"Qc": [[1, 2], [2, 1]]})"), "positive definite");
  ExpectError(With(R"(, "certificate": {"Qo": [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]})"), "symmetric");
  ExpectError(With(R"(, "compensation": {"h_u": "model"})"), "compensation.h_u = \"model\"");
  ExpectError(With(R"(, "compensation": {"w_c": 1})"),
              "compensation.w_c = 1: expected true or false");
  ExpectError(With(R"(, "compensation": {"h_u": "reference"})"), "compensation.ft");
  ExpectError(With(R"(, "disturbance": {"friction": {"fc": -1}})"),
              "disturbance.friction.fc = -1: expected a number in [0, 1e+15]");
  ExpectError(With(R"(, "disturbance": {"friction": {"fc": [-1]}})"),
              "disturbance.friction.fc[0] = -1: expected a number in [0, 1e+15]");
  ExpectError(With(R"(, "disturbance": {"q": {"type": "square", "amplitude": 1}})"),
              "disturbance.q.type = \"square\"");
  ExpectError(With(R"(, "disturbance": {"q": {"amplitude": 1}})"), "disturbance.q.omega = missing");
  ExpectError(With(R"(, "bounds": {"qt": -1})"), "bounds.qt = -1");
  ExpectError(With(R"(, "trajectory": {"type": "constant", "amplitude": 1, "omega": 2})"),
              "trajectory.omega");
  ExpectError(With(R"(, "simulation": {"t_final": 0})"), "simulation.t_final = 0");
  ExpectError(With(R"(, "simulation": {"mode": "discrete"})"), "simulation.mode = \"discrete\"");
  ExpectError(With(R"(, "simulation": {"sample_rate": -5})"), "simulation.sample_rate = -5");
  ExpectError(With(R"(, "description": 5)"), "description = 5");
  ExpectError(With(R"(, "simulation": {"observer": "tustin"})"),
              "simulation.observer = \"tustin\"");
  ExpectError(With(R"(, "simulation": {"encoder_bits": 63})"), "simulation.encoder_bits = 63");
  ExpectError(With(R"(, "simulation": {"encoder_bits": 1.5})"), "simulation.encoder_bits = 1.5");
  ExpectError(With(R"(, "simulation": {"rtol": 0.5})"), "simulation.rtol = 0.5");
  ExpectError(With(R"(, "simulation": {"noise_std": -1})"), "simulation.noise_std = -1");
  ExpectError(With(R"(, "simulation": {"delay": "yes"})"), "simulation.delay");
  ExpectError(With(R"(, "simulation": {"output_rate": 0})"), "simulation.output_rate = 0");
  ExpectError(With(R"(, "simulation": {"seed": -3})"), "simulation.seed = -3");
  ExpectError(With(R"(, "trajectory": {"type": "rest_to_rest", "to": 1})"),
              "trajectory.duration = missing");
  ExpectError(With(R"(, "trajectory": {"type": "rest_to_rest", "to": 1, "duration": 0})"),
              "trajectory.duration[0] = 0");
  ExpectError(
      With(R"(, "trajectory": {"type": "rest_to_rest", "to": 1, "duration": 1, "omega": 2})"),
      "trajectory.omega");
  ExpectError(With(R"(, "disturbance": {"q": {"type": "sum"}})"),
              "disturbance.q.components = missing");
  ExpectError(With(R"(, "disturbance": {"q": {"type": "sum", "components": [{"amplitude": 1}]}})"),
              "disturbance.q.components[0].omega = missing");
  ExpectError(
      With(
          R"(, "disturbance": {"q": {"type": "sum", "components": [{"amplitude": 1, "omega": 1, "x": 0}]}})"),
      "unknown key 'disturbance.q.components[0].x'");
  // A valid custom weight and w_c off parse.
  const Scenario s = ParseScenario(With(R"(, "certificate": {"Qc": [[2, 0.5], [0.5, 1]]},
      "compensation": {"w_c": false, "h_u": "estimate", "fc": 0.2, "ft": 100})"));
  EXPECT_DOUBLE_EQ(s.weights.Qc(0, 1), 0.5);
  EXPECT_EQ(s.compensation.w_c, DisturbanceCompensation::kOff);
  EXPECT_EQ(s.compensation.h_u, HuDesign::kEstimate);
  // The simulation's own fields, a rest-to-rest move and a sum-of-sines q.
  const Scenario t = ParseScenario(With(R"(, "simulation": {"mode": "sampled", "observer": "euler",
      "delay": true, "encoder_bits": 32, "noise_std": 1e-6, "seed": 7, "substeps": 2},
      "trajectory": {"type": "rest_to_rest", "from": 0, "to": 0.5, "start": 1, "duration": 2},
      "disturbance": {"q": {"type": "sum", "components": [{"amplitude": 0.1, "omega": 2},
                                                          {"amplitude": 0.2, "omega": 5, "phase": 1}]}})"));
  EXPECT_EQ(t.simulation.observer, SimulationSettings::Discretization::kForwardEuler);
  EXPECT_TRUE(t.simulation.delay);
  EXPECT_EQ(t.simulation.encoder_bits, 32);
  EXPECT_EQ(t.simulation.seed, 7u);
  EXPECT_EQ(t.trajectory.axes()[0].type, AxisTrajectory::Type::kRestToRest);
  ASSERT_EQ(t.disturbance.q->components.size(), 2u);
  EXPECT_DOUBLE_EQ(t.disturbance.q->RateBound()[0], 0.1 * 2 + 0.2 * 5);
  EXPECT_DOUBLE_EQ(t.disturbance.q->AmplitudeBound()[0], 0.3);
}

TEST(Scenario, FilesAndShippedScenarios) {
  EXPECT_THROW(LoadScenarioFile("/nonexistent/file.json"), std::invalid_argument);
  // Every shipped scenario parses (paper simulation study, telescope, examples).
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(
           std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios"))
    if (e.path().extension() == ".json") {
      EXPECT_NO_THROW(LoadScenarioFile(e.path().string())) << e.path();
      ++files;
    }
  EXPECT_GE(files, 21);
  for (const char* name : {"paper_plant.json", "table2_gains.json", "small_qc.json"}) {
    const std::string path = std::string(ADRCERT_SOURCE_DIR) + "/notebooks-data/scenarios/" + name;
    EXPECT_NO_THROW(LoadScenarioFile(path)) << path;
  }
  const Scenario d = DefaultScenario();
  EXPECT_EQ(d.n(), 1);
  EXPECT_DOUBLE_EQ(d.plant.T[0], 0.1);
  EXPECT_DOUBLE_EQ(d.gains.kappa, 0.01);
}

// One field list (SimulationSettings::Serialize) drives both the reader and the report's
// writer: what `simulate --json` echoes as "settings" reads back to the same settings.
TEST(Scenario, SimulationSettingsRoundTripThroughTheFieldList) {
  Scenario s = ParseScenario(R"({"plant": {"B": [[1, 0.2], [0, 2]], "T": [0.1, 0.2]},
      "gains": {"omega": 5, "kappa": 0.1},
      "simulation": {"t_final": 3.5, "mode": "sampled", "rtol": 1e-6, "atol": 1e-9,
        "sample_rate": 2000, "observer": "euler", "delay": true, "encoder_bits": 20,
        "noise_std": 1e-7, "seed": 42, "substeps": 3, "output_rate": 50,
        "divergence_threshold": 1e6, "initial": {"x1": [0.1, -0.2], "z3": 2}}})");
  const nlohmann::json out = nlohmann::json::parse(SimulateJson(s, SimulationResult{}));
  ASSERT_TRUE(out.contains("settings"));
  nlohmann::json file = {{"plant", {{"B", {{1, 0.2}, {0, 2}}}, {"T", {0.1, 0.2}}}},
                         {"gains", {{"omega", 5}, {"kappa", 0.1}}},
                         {"simulation", out["settings"]}};
  const Scenario t = ParseScenario(file.dump());
  const SimulationSettings &a = s.simulation, &b = t.simulation;
  EXPECT_EQ(a.t_final, b.t_final);
  EXPECT_EQ(a.mode, b.mode);
  EXPECT_EQ(a.rtol, b.rtol);
  EXPECT_EQ(a.atol, b.atol);
  EXPECT_EQ(a.sample_rate, b.sample_rate);
  EXPECT_EQ(a.observer, b.observer);
  EXPECT_EQ(a.delay, b.delay);
  EXPECT_EQ(a.encoder_bits, b.encoder_bits);
  EXPECT_EQ(a.noise_std, b.noise_std);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.substeps, b.substeps);
  EXPECT_EQ(a.output_rate, b.output_rate);
  EXPECT_EQ(a.divergence_threshold, b.divergence_threshold);
  for (const auto& [x, y] : {std::pair{&a.x1, &b.x1},
                             {&a.x2, &b.x2},
                             {&a.u, &b.u},
                             {&a.z1, &b.z1},
                             {&a.z2, &b.z2},
                             {&a.z3, &b.z3}})
    EXPECT_EQ(*x, *y);
  EXPECT_EQ(b.x1, (Eigen::VectorXd(2) << 0.1, -0.2).finished());
  EXPECT_EQ(b.z3, Eigen::VectorXd::Constant(2, 2.0));
  // encoder_bits 0 means "no quantization" and is accepted from a file too.
  EXPECT_EQ(ParseScenario(R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 1, "kappa": 0.1},
      "simulation": {"encoder_bits": 0}})")
                .simulation.encoder_bits,
            0);
}

// Parsing limits: refused before parsing, exit 2 in the CLI.
TEST(Scenario, ParsingLimits) {
  auto message = [](const std::string& text) {
    try {
      ParseScenario(text, "s.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string ok = R"({"plant": {"B": 1, "T": 0.1}, "gains": {"omega": 1, "kappa": 0.1}})";
  EXPECT_EQ(message(ok), "accepted");
  // 1e5 levels of nesting crashed the process (stack overflow); refused by the pre-scan.
  const std::string deep =
      R"({"plant": {"B": )" + std::string(100000, '[') + std::string(100000, ']') + "}}";
  EXPECT_EQ(message(deep).rfind("s.json: JSON nested deeper than 64 levels at line 1", 0), 0u)
      << message(deep);
  // Brackets inside strings are not nesting.
  EXPECT_EQ(message(R"({"description": ")" + std::string(1000, '[') +
                    R"(", "plant": {"B": 1, "T": 0.1}, "gains": {"omega": 1, "kappa": 0.1}})"),
            "accepted");
  EXPECT_EQ(message(std::string(kMaxScenarioBytes + 1, ' ')).rfind("s.json: 1048577 bytes", 0), 0u);
  EXPECT_EQ(
      message(R"({"plant": {"B": 1, "T": 0.1, "T": -1}, "gains": {"omega": 1, "kappa": 0.1}})"),
      "s.json: duplicate key 'plant.T': expected each key once per object");
  EXPECT_EQ(message(R"({"plant": {"B": 1, "T": 1e400}, "gains": {"omega": 1, "kappa": 0.1}})")
                .rfind("s.json: plant.T: number overflow parsing '1e400'", 0),
            0u);
  EXPECT_EQ(message("81e810").rfind("s.json: <top level>: number overflow", 0), 0u);
  // A file that never ends is read only up to the limit.
  EXPECT_THROW(LoadScenarioFile("/dev/zero"), std::invalid_argument);
}

}  // namespace
}  // namespace adrcert
