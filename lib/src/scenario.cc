#include "adrcert/scenario.h"

#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "check.h"

namespace adrcert {

namespace {
using json = nlohmann::json;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::Fail;
using internal::Num;

std::string Show(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string Join(std::initializer_list<const char*> keys) {
  std::string out;
  for (const char* k : keys) out += (out.empty() ? "" : ", ") + std::string(k);
  return out;
}

void CheckObject(const json& j, const std::string& path,
                 std::initializer_list<const char*> allowed) {
  if (!j.is_object()) Fail(path, Show(j), "a JSON object with keys from {" + Join(allowed) + "}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* k : allowed) ok = ok || it.key() == k;
    if (!ok)
      throw std::invalid_argument("unknown key '" + (path.empty() ? "" : path + ".") + it.key() +
                                  "': expected one of {" + Join(allowed) + "}");
  }
}

std::string Sub(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

double Number(const json& j, const std::string& path) {
  if (!j.is_number()) Fail(path, Show(j), "a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(path, Show(j), "a finite number");
  return x;
}

double Positive(const json& j, const std::string& path) {
  const double x = Number(j, path);
  if (!(x > 0.0)) Fail(path, Num(x), "a positive number");
  return x;
}

double NonNegative(const json& j, const std::string& path) {
  const double x = Number(j, path);
  if (!(x >= 0.0)) Fail(path, Num(x), "a number >= 0");
  return x;
}

bool Bool(const json& j, const std::string& path) {
  if (!j.is_boolean()) Fail(path, Show(j), "true or false");
  return j.get<bool>();
}

std::string String(const json& j, const std::string& path,
                   std::initializer_list<const char*> choices) {
  if (!j.is_string()) Fail(path, Show(j), "one of the strings {" + Join(choices) + "}");
  const std::string s = j.get<std::string>();
  for (const char* c : choices)
    if (s == c) return s;
  Fail(path, "\"" + s + "\"", "one of {" + Join(choices) + "}");
}

// A per-axis vector: an array of n numbers, or one number used for every axis.
VectorXd AxisVector(const json& j, const std::string& path, int n) {
  if (j.is_number()) return VectorXd::Constant(n, Number(j, path));
  if (!j.is_array())
    Fail(path, Show(j), "a number or an array of " + std::to_string(n) + " numbers (per axis)");
  if (static_cast<int>(j.size()) != n)
    Fail(path, "an array of length " + std::to_string(j.size()),
         "length " + std::to_string(n) + " (one entry per axis)");
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = Number(j[i], path + "[" + std::to_string(i) + "]");
  return v;
}

// A matrix: an array of rows; a plain number is accepted for a 1x1 matrix.
MatrixXd Matrix(const json& j, const std::string& path, int rows) {
  if (j.is_number() && rows == 1) return MatrixXd::Constant(1, 1, Number(j, path));
  const std::string expected =
      "an array of " + std::to_string(rows) + " rows of " + std::to_string(rows) + " numbers";
  if (!j.is_array()) Fail(path, Show(j), expected);
  if (static_cast<int>(j.size()) != rows)
    Fail(path, "an array of " + std::to_string(j.size()) + " rows", expected);
  MatrixXd M(rows, rows);
  for (int r = 0; r < rows; ++r) {
    const json& row = j[r];
    const std::string rp = path + "[" + std::to_string(r) + "]";
    if (!row.is_array() || static_cast<int>(row.size()) != rows)
      Fail(rp, Show(row), "a row of " + std::to_string(rows) + " numbers");
    for (int c = 0; c < rows; ++c) M(r, c) = Number(row[c], rp + "[" + std::to_string(c) + "]");
  }
  return M;
}

int AxisCount(const json& B) {
  if (B.is_number()) return 1;
  if (B.is_array() && !B.empty()) return static_cast<int>(B.size());
  Fail("plant.B", Show(B), "a number (n = 1) or a non-empty square matrix (array of rows)");
}

void ParsePlant(const json& j, Scenario& s) {
  CheckObject(j, "plant", {"B", "T", "B_model"});
  if (!j.contains("B")) Fail("plant.B", "missing", "the n x n input matrix");
  if (!j.contains("T")) Fail("plant.T", "missing", "the input time constants (per axis) [s]");
  const int n = AxisCount(j["B"]);
  s.plant.B = Matrix(j["B"], "plant.B", n);
  s.plant.B_model = j.contains("B_model") ? Matrix(j["B_model"], "plant.B_model", n) : s.plant.B;
  s.plant.T = AxisVector(j["T"], "plant.T", n);
  ValidatePlant(s.plant);
}

void ParseGains(const json& j, Scenario& s) {
  const int n = s.n();
  CheckObject(j, "gains",
              {"omega", "kappa", "observer", "controller", "Kp", "Kd", "K1", "K2", "K3"});
  const bool physical = j.contains("Kp") || j.contains("Kd") || j.contains("K1") ||
                        j.contains("K2") || j.contains("K3");
  if (physical) {
    for (const char* k : {"observer", "controller"})
      if (j.contains(k))
        Fail(Sub("gains", k), "given together with physical gains",
             "either the scaled form (omega, kappa, observer, controller) or the physical "
             "form (Kp, Kd, K1, K2, K3), not both");
    for (const char* k : {"Kp", "Kd", "K1", "K2", "K3"})
      if (!j.contains(k))
        Fail(Sub("gains", k), "missing", "all of Kp, Kd, K1, K2, K3 in the physical form");
    PhysicalGains p;
    p.Kp = AxisVector(j["Kp"], "gains.Kp", n);
    p.Kd = AxisVector(j["Kd"], "gains.Kd", n);
    p.K1 = AxisVector(j["K1"], "gains.K1", n);
    p.K2 = AxisVector(j["K2"], "gains.K2", n);
    p.K3 = AxisVector(j["K3"], "gains.K3", n);
    ValidateGains(p, n, "gains");
    ScalingChoice choice = DefaultScaling(p);
    if (j.contains("omega")) choice.omega = Positive(j["omega"], "gains.omega");
    if (j.contains("kappa")) choice.kappa = Positive(j["kappa"], "gains.kappa");
    s.gains_form = GainsForm::kPhysical;
    s.scaled = ToScaled(p, choice.omega, choice.kappa);
    s.physical = p;
    return;
  }
  if (!j.contains("omega")) Fail("gains.omega", "missing", "the observer bandwidth omega > 0");
  if (!j.contains("kappa"))
    Fail("gains.kappa", "missing", "the relative controller bandwidth kappa > 0");
  ScaledGains g =
      BandwidthGains(n, Positive(j["omega"], "gains.omega"), Positive(j["kappa"], "gains.kappa"));
  if (j.contains("observer")) {
    const json& o = j["observer"];
    if (!o.is_array() || o.size() != 3)
      Fail("gains.observer", Show(o), "an array of the three scaled observer gains [K1, K2, K3]");
    g.k1 = AxisVector(o[0], "gains.observer[0]", n);
    g.k2 = AxisVector(o[1], "gains.observer[1]", n);
    g.k3 = AxisVector(o[2], "gains.observer[2]", n);
  }
  if (j.contains("controller")) {
    const json& c = j["controller"];
    if (!c.is_array() || c.size() != 2)
      Fail("gains.controller", Show(c), "an array of the two scaled controller gains [Kp, Kd]");
    g.kp = AxisVector(c[0], "gains.controller[0]", n);
    g.kd = AxisVector(c[1], "gains.controller[1]", n);
  }
  ValidateGains(g, n, "gains");
  s.gains_form = GainsForm::kScaled;
  s.scaled = g;
  s.physical = ToPhysical(g);
}

MatrixXd Weight(const json& j, const std::string& path, int size) {
  if (j.is_string()) {
    String(j, path, {"identity"});
    return MatrixXd::Identity(size, size);
  }
  return Matrix(j, path, size);
}

void ParseCertificate(const json& j, Scenario& s) {
  CheckObject(j, "certificate", {"Qc", "Qo"});
  const int n = s.n();
  if (j.contains("Qc")) s.weights.Qc = Weight(j["Qc"], "certificate.Qc", 2 * n);
  if (j.contains("Qo")) s.weights.Qo = Weight(j["Qo"], "certificate.Qo", 3 * n);
  ValidateWeights(s.weights, n);
}

VectorXd NonNegativeVector(const json& j, const std::string& path, int n) {
  VectorXd v = AxisVector(j, path, n);
  for (int i = 0; i < n; ++i)
    if (!(v[i] >= 0.0)) Fail(path + "[" + std::to_string(i) + "]", Num(v[i]), "a number >= 0");
  return v;
}

VectorXd Required(const json& j, const std::string& path, const char* key, int n,
                  const char* what) {
  if (!j.contains(key)) Fail(Sub(path, key), "missing", what);
  return AxisVector(j[key], Sub(path, key), n);
}

SineComponent Component(const json& j, const std::string& path, int n, bool constant) {
  SineComponent c;
  c.amplitude = Required(j, path, "amplitude", n, "a number or per-axis array");
  if (constant) {
    if (j.contains("omega"))
      Fail(Sub(path, "omega"), Show(j["omega"]), "no omega for type \"constant\"");
    if (j.contains("phase"))
      Fail(Sub(path, "phase"), Show(j["phase"]), "no phase for type \"constant\"");
    c.omega = VectorXd::Zero(n);
    c.phase = VectorXd::Constant(n, std::acos(0.0));  // sin(π/2) = 1
  } else {
    c.omega = NonNegativeVector(j.contains("omega") ? j["omega"] : json(), Sub(path, "omega"), n);
    c.phase =
        j.contains("phase") ? AxisVector(j["phase"], Sub(path, "phase"), n) : VectorXd::Zero(n);
  }
  return c;
}

DisturbanceSignal QSignal(const json& j, const std::string& path, int n) {
  CheckObject(j, path, {"type", "amplitude", "omega", "phase", "components"});
  const std::string type = j.contains("type")
                               ? String(j["type"], Sub(path, "type"), {"sine", "constant", "sum"})
                               : "sine";
  DisturbanceSignal q;
  if (type == "sum") {
    for (const char* k : {"amplitude", "omega", "phase"})
      if (j.contains(k))
        Fail(Sub(path, k), Show(j[k]),
             std::string("no top-level ").append(k).append(" for type \"sum\" (use components)"));
    if (!j.contains("components") || !j["components"].is_array() || j["components"].empty())
      Fail(Sub(path, "components"), j.contains("components") ? Show(j["components"]) : "missing",
           "a non-empty array of {amplitude, omega, phase}");
    for (std::size_t c = 0; c < j["components"].size(); ++c) {
      const std::string cp = Sub(path, "components") + "[" + std::to_string(c) + "]";
      CheckObject(j["components"][c], cp, {"amplitude", "omega", "phase"});
      if (!j["components"][c].contains("omega"))
        Fail(Sub(cp, "omega"), "missing", "the angular frequency [rad/s]");
      q.components.push_back(Component(j["components"][c], cp, n, false));
    }
    return q;
  }
  if (j.contains("components"))
    Fail(Sub(path, "components"), Show(j["components"]), "components only for type \"sum\"");
  if (type == "sine" && !j.contains("omega"))
    Fail(Sub(path, "omega"), "missing", "the angular frequency [rad/s] (number or per axis)");
  q.components.push_back(Component(j, path, n, type == "constant"));
  return q;
}

Trajectory ParseTrajectory(const json& j, int n) {
  const std::string path = "trajectory";
  CheckObject(j, path, {"type", "amplitude", "omega", "from", "to", "start", "duration"});
  const std::string type = j.contains("type") ? String(j["type"], Sub(path, "type"),
                                                       {"sine", "constant", "rest_to_rest"})
                                              : "sine";
  std::vector<AxisTrajectory> axes(n);
  auto forbid = [&](std::initializer_list<const char*> keys) {
    for (const char* k : keys)
      if (j.contains(k))
        Fail(Sub(path, k), Show(j[k]),
             std::string("no ").append(k).append(" for type \"").append(type).append("\""));
  };
  if (type == "rest_to_rest") {
    forbid({"amplitude", "omega"});
    const VectorXd from =
        j.contains("from") ? AxisVector(j["from"], "trajectory.from", n) : VectorXd::Zero(n);
    const VectorXd to = Required(j, path, "to", n, "the target position per axis");
    const VectorXd start =
        j.contains("start") ? AxisVector(j["start"], "trajectory.start", n) : VectorXd::Zero(n);
    const VectorXd dur = Required(j, path, "duration", n, "the move duration per axis [s]");
    for (int i = 0; i < n; ++i) {
      axes[i].type = AxisTrajectory::Type::kRestToRest;
      axes[i].from = from[i];
      axes[i].to = to[i];
      axes[i].start = start[i];
      axes[i].duration = dur[i];
    }
  } else {
    forbid({"from", "to", "start", "duration"});
    const VectorXd amp = Required(j, path, "amplitude", n, "a number or per-axis array");
    VectorXd om = VectorXd::Zero(n);
    if (type == "sine") {
      om = NonNegativeVector(j.contains("omega") ? j["omega"] : json(), "trajectory.omega", n);
      if (!j.contains("omega"))
        Fail("trajectory.omega", "missing", "the angular frequency [rad/s]");
    } else {
      forbid({"omega"});
    }
    for (int i = 0; i < n; ++i) {
      axes[i].type = type == "sine" ? AxisTrajectory::Type::kSine : AxisTrajectory::Type::kConstant;
      axes[i].amplitude = amp[i];
      axes[i].omega = om[i];
    }
  }
  Trajectory t(axes);
  ValidateTrajectory(t, n);
  return t;
}

void ParseDisturbance(const json& j, Scenario& s) {
  CheckObject(j, "disturbance", {"friction", "q"});
  const int n = s.n();
  if (j.contains("friction")) {
    const json& f = j["friction"];
    CheckObject(f, "disturbance.friction", {"fc", "ft"});
    Friction fr;
    if (!f.contains("fc")) Fail("disturbance.friction.fc", "missing", "the Coulomb level per axis");
    fr.fc = AxisVector(f["fc"], "disturbance.friction.fc", n);
    for (int i = 0; i < n; ++i)
      if (!(fr.fc[i] >= 0.0))
        Fail("disturbance.friction.fc[" + std::to_string(i) + "]", Num(fr.fc[i]), "a number >= 0");
    if (f.contains("ft")) fr.ft = Positive(f["ft"], "disturbance.friction.ft");
    s.disturbance.friction = fr;
  }
  if (j.contains("q")) s.disturbance.q = QSignal(j["q"], "disturbance.q", n);
}

void ParseCompensation(const json& j, Scenario& s) {
  CheckObject(j, "compensation", {"w_c", "h_u", "fc", "ft"});
  const int n = s.n();
  if (j.contains("w_c"))
    s.compensation.w_c = Bool(j["w_c"], "compensation.w_c") ? DisturbanceCompensation::kObserver
                                                            : DisturbanceCompensation::kOff;
  if (j.contains("h_u")) {
    const std::string hu = String(j["h_u"], "compensation.h_u", {"none", "reference", "estimate"});
    s.compensation.h_u = hu == "none"        ? HuDesign::kNone
                         : hu == "reference" ? HuDesign::kReference
                                             : HuDesign::kEstimate;
  }
  if (j.contains("fc")) {
    s.compensation.fc = AxisVector(j["fc"], "compensation.fc", n);
    for (int i = 0; i < n; ++i)
      if (!(s.compensation.fc[i] >= 0.0))
        Fail("compensation.fc[" + std::to_string(i) + "]", Num(s.compensation.fc[i]),
             "a number >= 0");
  }
  if (j.contains("ft")) s.compensation.ft = Positive(j["ft"], "compensation.ft");
}

void ParseBounds(const json& j, Scenario& s) {
  CheckObject(j, "bounds", {"h1a", "h1b", "h2a", "h2b", "qz1", "qz2", "qu", "qt"});
  DerivativeBounds& b = s.bounds;
  const std::pair<const char*, double*> fields[] = {
      {"h1a", &b.h1a}, {"h1b", &b.h1b}, {"h2a", &b.h2a}, {"h2b", &b.h2b},
      {"qz1", &b.qz1}, {"qz2", &b.qz2}, {"qu", &b.qu},   {"qt", &b.qt}};
  for (const auto& [key, dst] : fields)
    if (j.contains(key)) *dst = NonNegative(j[key], Sub("bounds", key));
}

void ParseSimulation(const json& j, Scenario& s) {
  CheckObject(
      j, "simulation",
      {"t_final", "mode", "rtol", "atol", "sample_rate", "observer", "delay", "encoder_bits",
       "noise_std", "seed", "substeps", "output_rate", "divergence_threshold", "initial"});
  const int n = s.n();
  SimulationSettings& sim = s.simulation;
  if (j.contains("t_final")) sim.t_final = Positive(j["t_final"], "simulation.t_final");
  if (j.contains("mode"))
    sim.mode = String(j["mode"], "simulation.mode", {"continuous", "sampled"}) == "continuous"
                   ? SimulationSettings::Mode::kContinuous
                   : SimulationSettings::Mode::kSampled;
  if (j.contains("sample_rate"))
    sim.sample_rate = Positive(j["sample_rate"], "simulation.sample_rate");
  if (j.contains("rtol")) {
    sim.rtol = Positive(j["rtol"], "simulation.rtol");
    if (!(sim.rtol <= 0.1)) Fail("simulation.rtol", Num(sim.rtol), "a tolerance in (0, 0.1]");
  }
  if (j.contains("atol")) sim.atol = Positive(j["atol"], "simulation.atol");
  if (j.contains("observer"))
    sim.observer = String(j["observer"], "simulation.observer", {"zoh", "euler"}) == "zoh"
                       ? SimulationSettings::Discretization::kZeroOrderHold
                       : SimulationSettings::Discretization::kForwardEuler;
  if (j.contains("delay")) sim.delay = Bool(j["delay"], "simulation.delay");
  auto integer = [&](const char* key, long long lo, long long hi) {
    const json& v = j[key];
    const std::string path = Sub("simulation", key);
    const std::string range =
        "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    if (!v.is_number_integer()) Fail(path, Show(v), range);
    const long long x = v.get<long long>();
    if (x < lo || x > hi) Fail(path, Show(v), range);
    return x;
  };
  if (j.contains("encoder_bits"))
    sim.encoder_bits = static_cast<int>(integer("encoder_bits", 1, 62));
  if (j.contains("seed")) sim.seed = static_cast<unsigned>(integer("seed", 0, 4294967295LL));
  if (j.contains("substeps")) sim.substeps = static_cast<int>(integer("substeps", 1, 1000));
  if (j.contains("noise_std")) sim.noise_std = NonNegative(j["noise_std"], "simulation.noise_std");
  if (j.contains("output_rate"))
    sim.output_rate = Positive(j["output_rate"], "simulation.output_rate");
  if (j.contains("divergence_threshold"))
    sim.divergence_threshold =
        Positive(j["divergence_threshold"], "simulation.divergence_threshold");
  if (j.contains("initial")) {
    const json& init = j["initial"];
    CheckObject(init, "simulation.initial", {"x1", "x2", "u", "z1", "z2", "z3"});
    const std::pair<const char*, VectorXd*> fields[] = {{"x1", &sim.x1}, {"x2", &sim.x2},
                                                        {"u", &sim.u},   {"z1", &sim.z1},
                                                        {"z2", &sim.z2}, {"z3", &sim.z3}};
    for (const auto& [key, dst] : fields)
      if (init.contains(key)) *dst = AxisVector(init[key], Sub("simulation.initial", key), n);
  }
}

void SetDefaults(Scenario& s) {
  const int n = s.n();
  s.weights = IdentityWeights(n);
  s.trajectory = Trajectory(std::vector<AxisTrajectory>(n));  // sin(10 t) per axis
  for (VectorXd* v : {&s.simulation.x1, &s.simulation.x2, &s.simulation.u, &s.simulation.z1,
                      &s.simulation.z2, &s.simulation.z3})
    *v = VectorXd::Zero(n);
  s.compensation.fc = VectorXd::Zero(n);
}

// compensation.fc / ft default to those of disturbance.friction.
void ResolveCompensationDefaults(const json& root, Scenario& s) {
  const json* c = root.contains("compensation") ? &root["compensation"] : nullptr;
  if (s.disturbance.friction) {
    if (!c || !c->contains("fc")) s.compensation.fc = s.disturbance.friction->fc;
    if (!c || !c->contains("ft")) s.compensation.ft = s.disturbance.friction->ft;
  }
  if (s.compensation.h_u != HuDesign::kNone && !(s.compensation.ft > 0.0))
    Fail("compensation.ft", Num(s.compensation.ft),
         "a positive steepness (give compensation.ft or disturbance.friction.ft) when h_u is "
         "not \"none\"");
}
}  // namespace

Eigen::VectorXd DisturbanceSignal::AmplitudeBound() const {
  Eigen::VectorXd b =
      Eigen::VectorXd::Zero(components.empty() ? 0 : components[0].amplitude.size());
  for (const SineComponent& c : components) b += c.amplitude.cwiseAbs();
  return b;
}

Eigen::VectorXd DisturbanceSignal::RateBound() const {
  Eigen::VectorXd b =
      Eigen::VectorXd::Zero(components.empty() ? 0 : components[0].amplitude.size());
  for (const SineComponent& c : components)
    b += c.amplitude.cwiseAbs().cwiseProduct(c.omega.cwiseAbs());
  return b;
}

Scenario DefaultScenario() {
  Scenario s;
  s.plant = MakePlant(MatrixXd::Ones(1, 1), VectorXd::Constant(1, 0.1));
  SetDefaults(s);
  s.gains_form = GainsForm::kScaled;
  s.scaled = BandwidthGains(1, 1.0, 0.01);
  s.physical = ToPhysical(s.scaled);
  return s;
}

Scenario ParseScenario(const std::string& text, const std::string& source) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    std::string msg = e.what();
    if (const auto p = msg.find("] ");
        msg.rfind("[json.exception", 0) == 0 && p != std::string::npos)
      msg = msg.substr(p + 2);
    throw std::invalid_argument(source + ": malformed JSON: " + msg);
  }
  try {
    CheckObject(root, "",
                {"description", "plant", "gains", "certificate", "compensation", "disturbance",
                 "bounds", "trajectory", "simulation"});
    if (root.contains("description") && !root["description"].is_string())
      Fail("description", Show(root["description"]), "a string");
    if (!root.contains("plant")) Fail("plant", "missing", "an object with B and T");
    if (!root.contains("gains")) Fail("gains", "missing", "the scaled or physical gains");
    Scenario s;
    s.source = source;
    ParsePlant(root["plant"], s);
    SetDefaults(s);
    ParseGains(root["gains"], s);
    if (root.contains("certificate")) ParseCertificate(root["certificate"], s);
    if (root.contains("disturbance")) ParseDisturbance(root["disturbance"], s);
    if (root.contains("compensation")) ParseCompensation(root["compensation"], s);
    ResolveCompensationDefaults(root, s);
    if (root.contains("bounds")) {
      ParseBounds(root["bounds"], s);
      s.bounds_given = true;
    }
    if (root.contains("trajectory")) s.trajectory = ParseTrajectory(root["trajectory"], s.n());
    if (root.contains("simulation")) ParseSimulation(root["simulation"], s);
    return s;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

Scenario LoadScenarioFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open scenario file for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ParseScenario(ss.str(), path);
}

}  // namespace adrcert
