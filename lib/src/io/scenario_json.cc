#include "adrcert/io/scenario_json.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "adrcert/model/valid_ranges.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/work_budget.h"
#include "json_fields.h"

namespace adrcert {

namespace {
using Eigen::MatrixXd;
using Eigen::VectorXd;
using internal::CheckObject;
using internal::Fail;
using internal::json;
using internal::Num;
using internal::Show;
using internal::Sub;

bool Bool(const json& j, const std::string& path) { return internal::ReadBool(j, path); }
std::string String(const json& j, const std::string& path,
                   std::initializer_list<const char*> choices) {
  return internal::ReadChoice(j, path, std::vector<std::string>(choices.begin(), choices.end()));
}
VectorXd AxisVector(const json& j, const std::string& path, int n,
                    NumberRule rule = NumberRule::Finite()) {
  return internal::ReadAxisVector(j, path, n, rule);
}
MatrixXd Matrix(const json& j, const std::string& path, int rows) {
  return internal::ReadMatrix(j, path, rows);
}

int AxisCount(const json& B) {
  if (B.is_number()) return 1;
  // The size is checked before any n x n matrix is allocated (150 000 numbers would ask
  // for 180 GB). No command takes more than kMaxAxesSimulation axes; up to kMaxParsedAxes
  // the command's own budget says so (CheckAxisBudget), beyond, the parser.
  constexpr std::size_t kMaxParsedAxes = 1024;
  if (B.is_array() && B.size() > kMaxParsedAxes)
    Fail("plant.B", "an array of " + std::to_string(B.size()) + " rows",
         "at most " + std::to_string(kMaxAxesSimulation) + " axes (rows)");
  if (B.is_array() && !B.empty()) return static_cast<int>(B.size());
  Fail("plant.B", Show(B), "a number (n = 1) or a non-empty square matrix (array of rows)");
}

void ParsePlant(const json& j, Plant& plant) {
  CheckObject(j, "plant", {"B", "T", "B_model"});
  if (!j.contains("B")) Fail("plant.B", "missing", "the n x n input matrix");
  if (!j.contains("T")) Fail("plant.T", "missing", "the input time constants (per axis) [s]");
  const int n = AxisCount(j["B"]);
  plant.B = Matrix(j["B"], "plant.B", n);
  plant.B_model = j.contains("B_model") ? Matrix(j["B_model"], "plant.B_model", n) : plant.B;
  plant.T = AxisVector(j["T"], "plant.T", n, ranges::kTimeConstant);
  ValidatePlant(plant);
}

// [lo, hi] or one pair per axis ([[lo, hi], ...]); `per_axis_only`: a single pair is
// repeated for every axis.
void ReadPairs(const json& j, const std::string& path, int n, bool per_axis_only,
               Eigen::VectorXd* lo, Eigen::VectorXd* hi, NumberRule rule) {
  const char* what = "[lo, hi] or one [lo, hi] pair per axis";
  auto pair = [&](const json& p, const std::string& at, double* a, double* b) {
    if (!p.is_array() || p.size() != 2) Fail(at, Show(p), what);
    *a = internal::ReadNumber(p[0], at + "[0]", rule);
    *b = internal::ReadNumber(p[1], at + "[1]", rule);
    if (!(*a <= *b)) Fail(at, Show(p), "[lo, hi] with lo <= hi");
  };
  if (!j.is_array() || j.empty()) Fail(path, Show(j), what);
  if (!j[0].is_array()) {
    double a = 0.0, b = 0.0;
    pair(j, path, &a, &b);
    const int m = per_axis_only ? n : 1;
    *lo = Eigen::VectorXd::Constant(m, a);
    *hi = Eigen::VectorXd::Constant(m, b);
    return;
  }
  if (static_cast<int>(j.size()) != n)
    Fail(path, Show(j), "one [lo, hi] pair per axis (" + std::to_string(n) + ")");
  lo->resize(n);
  hi->resize(n);
  for (int i = 0; i < n; ++i)
    pair(j[static_cast<std::size_t>(i)], path + "[" + std::to_string(i) + "]", &(*lo)[i],
         &(*hi)[i]);
}

Uncertainty ParseUncertainty(const json& j, const Scenario& s) {
  CheckObject(j, "uncertainty", {"B_scale", "T"});
  Uncertainty u;
  if (j.contains("B_scale"))
    ReadPairs(j["B_scale"], "uncertainty.B_scale", s.n(), false, &u.B_scale_lo, &u.B_scale_hi,
              ranges::kBScale);
  if (j.contains("T")) {
    ReadPairs(j["T"], "uncertainty.T", s.n(), true, &u.T_lo, &u.T_hi,
              NumberRule::Closed(0.0, ranges::kTimeConstant.hi, "[s]"));
    for (int i = 0; i < s.n(); ++i)
      if (u.T_hi[i] < ranges::kTimeConstant.lo ||
          (u.T_lo[i] > 0.0 && u.T_lo[i] < ranges::kTimeConstant.lo))
        Fail("uncertainty.T", internal::PairText(u.T_lo[i], u.T_hi[i]),
             "hi " + ranges::kTimeConstant.Range() + " and lo 0 or in that range");
  }
  ValidateUncertainty(u, s.plant);
  return u;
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
    if (j.contains("omega"))
      choice.omega = internal::ReadNumber(j["omega"], "gains.omega", ranges::kOmega);
    else if (!ranges::kOmega.Accepts(choice.omega))
      Fail("gains.K1", "max " + Num(3.0 * choice.omega),
           "max(K1)/3 (the default omega) " + ranges::kOmega.Range() + ", or give gains.omega");
    if (j.contains("kappa"))
      choice.kappa = internal::ReadNumber(j["kappa"], "gains.kappa", ranges::kKappa);
    else if (!ranges::kKappa.Accepts(choice.kappa))
      Fail("gains.Kd", "max " + Num(2.0 * choice.kappa * choice.omega),
           "max(Kd)/2/omega (the default kappa) " + ranges::kKappa.Range() +
               ", or give gains.kappa");
    s.gains_form = GainsForm::kPhysical;
    s.gains = ToScaled(p, choice.omega, choice.kappa);
    // The scaled form must lie in its range; the message names the physical field.
    const char* names[] = {"K1", "K2", "K3", "Kp", "Kd"};
    const char* divisor[] = {"omega", "omega^2", "omega^3", "(kappa*omega)^2", "kappa*omega"};
    const VectorXd* given[] = {&p.K1, &p.K2, &p.K3, &p.Kp, &p.Kd};
    const VectorXd* scaled[] = {&s.gains.k1, &s.gains.k2, &s.gains.k3, &s.gains.kp, &s.gains.kd};
    for (int k = 0; k < 5; ++k)
      for (int i = 0; i < n; ++i)
        if (const double x = (*scaled[k])[i]; !ranges::kScaledGain.Accepts(x))
          Fail(Sub("gains", names[k]) + "[" + std::to_string(i) + "]", Num((*given[k])[i]),
               std::string("a gain whose scaled form ") + names[k] + "/" + divisor[k] +
                   " (omega = " + Num(choice.omega) + ", kappa = " + Num(choice.kappa) + ") is " +
                   ranges::kScaledGain.Range() + ", got " + Num(x));
    return;
  }
  if (!j.contains("omega")) Fail("gains.omega", "missing", "the observer bandwidth omega > 0");
  if (!j.contains("kappa"))
    Fail("gains.kappa", "missing", "the relative controller bandwidth kappa > 0");
  ScaledGains g = BandwidthGains(n, internal::ReadNumber(j["omega"], "gains.omega", ranges::kOmega),
                                 internal::ReadNumber(j["kappa"], "gains.kappa", ranges::kKappa));
  // "observer": [K1, K2, K3], "controller": [Kp, Kd]; each entry a number or per axis.
  auto gain_list = [&](const char* key, std::initializer_list<Eigen::VectorXd*> dst,
                       const char* what) {
    if (!j.contains(key)) return;
    const json& a = j[key];
    const std::string path = Sub("gains", key);
    if (!a.is_array() || a.size() != dst.size()) Fail(path, Show(a), what);
    std::size_t k = 0;
    for (Eigen::VectorXd* v : dst) {
      *v = AxisVector(a[k], path + "[" + std::to_string(k) + "]", n);
      ++k;
    }
  };
  gain_list("observer", {&g.k1, &g.k2, &g.k3},
            "an array of the three scaled observer gains [K1, K2, K3]");
  gain_list("controller", {&g.kp, &g.kd}, "an array of the two scaled controller gains [Kp, Kd]");
  ValidateGains(g, n, "gains");
  s.gains_form = GainsForm::kScaled;
  s.gains = g;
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

VectorXd Required(const json& j, const std::string& path, const char* key, int n, const char* what,
                  NumberRule rule = NumberRule::Finite()) {
  if (!j.contains(key)) Fail(Sub(path, key), "missing", what);
  return AxisVector(j[key], Sub(path, key), n, rule);
}

SineComponent Component(const json& j, const std::string& path, int n, bool constant) {
  SineComponent c;
  c.amplitude = Required(j, path, "amplitude", n, "a number or per-axis array", ranges::kAmplitude);
  if (constant) {
    if (j.contains("omega"))
      Fail(Sub(path, "omega"), Show(j["omega"]), "no omega for type \"constant\"");
    if (j.contains("phase"))
      Fail(Sub(path, "phase"), Show(j["phase"]), "no phase for type \"constant\"");
    c.omega = VectorXd::Zero(n);
    c.phase = VectorXd::Constant(n, std::acos(0.0));  // sin(π/2) = 1
  } else {
    c.omega = AxisVector(j.contains("omega") ? j["omega"] : json(), Sub(path, "omega"), n,
                         ranges::kFrequency);
    c.phase = j.contains("phase") ? AxisVector(j["phase"], Sub(path, "phase"), n, ranges::kPhase)
                                  : VectorXd::Zero(n);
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
      om = AxisVector(j.contains("omega") ? j["omega"] : json(), "trajectory.omega", n,
                      ranges::kFrequency);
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
    CheckObject(f, "disturbance.friction", {"fc", "ft", "paper_sign"});
    Friction fr;
    if (!f.contains("fc")) Fail("disturbance.friction.fc", "missing", "the Coulomb level per axis");
    fr.fc = AxisVector(f["fc"], "disturbance.friction.fc", n, ranges::kLevel);
    if (f.contains("ft"))
      fr.ft = internal::ReadNumber(f["ft"], "disturbance.friction.ft", ranges::kSteepness);
    if (f.contains("paper_sign") && Bool(f["paper_sign"], "disturbance.friction.paper_sign"))
      fr.sign = FrictionSign::kPaperPrinted;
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
    s.compensation.fc = AxisVector(j["fc"], "compensation.fc", n, ranges::kLevel);
  }
  if (j.contains("ft"))
    s.compensation.ft = internal::ReadNumber(j["ft"], "compensation.ft", ranges::kSteepness);
}

// The field lists of DerivativeBounds and SimulationSettings (model/fields.h).
void ParseBounds(const json& j, Scenario& s) {
  internal::JsonFieldReader::Read(j, "bounds", s.n(), &s.bounds);
}

void ParseSimulation(const json& j, Scenario& s) {
  internal::JsonFieldReader::Read(j, "simulation", s.n(), &s.simulation);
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

namespace {
// nlohmann's message without its "[json.exception.…] " prefix.
std::string JsonMessage(const std::exception& e) {
  std::string msg = e.what();
  if (const auto p = msg.find("] "); msg.rfind("[json.exception", 0) == 0 && p != std::string::npos)
    msg = msg.substr(p + 2);
  return msg;
}

// Refuses nesting deeper than kMaxScenarioDepth before the parser builds (and would later
// recursively destroy) a deep tree: brackets are counted outside strings.
void CheckDepth(const std::string& text, const std::string& source) {
  int depth = 0, line = 1;
  bool in_string = false, escaped = false;
  for (const char ch : text) {
    if (ch == '\n') ++line;
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (ch == '\\')
        escaped = true;
      else if (ch == '"')
        in_string = false;
      continue;
    }
    if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      if (++depth > kMaxScenarioDepth)
        throw std::invalid_argument(source + ": JSON nested deeper than " +
                                    std::to_string(kMaxScenarioDepth) + " levels at line " +
                                    std::to_string(line) + ": expected a scenario object");
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
}
}  // namespace

Scenario ParseScenario(const std::string& text, const std::string& source) {
  if (text.size() > kMaxScenarioBytes)
    throw std::invalid_argument(source + ": " + std::to_string(text.size()) +
                                " bytes: expected a scenario of at most " +
                                std::to_string(kMaxScenarioBytes) + " bytes");
  // nlohmann's lexer ends the input at a NUL byte, which would accept valid JSON followed
  // by a NUL and anything at all.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos)
    throw std::invalid_argument(source + ": malformed JSON: a NUL byte at offset " +
                                std::to_string(nul) + ": expected JSON text, which has none");
  CheckDepth(text, source);
  json root;
  // The keys of the objects being parsed (duplicates are an error) and the path to the
  // value being read (named when a number is out of range).
  std::vector<std::vector<std::string>> keys;
  std::vector<std::string> path;
  auto where = [&] {
    std::string p;
    for (const std::string& k : path) p += (p.empty() ? "" : ".") + k;
    return p.empty() ? std::string("<top level>") : p;
  };
  const json::parser_callback_t check = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        keys.emplace_back();
        path.emplace_back();
        break;
      case json::parse_event_t::object_end:
        keys.pop_back();
        path.pop_back();
        break;
      case json::parse_event_t::key: {
        const std::string k = parsed.get<std::string>();
        for (const std::string& seen : keys.back())
          if (seen == k) {
            path.back() = k;
            throw std::invalid_argument(source + ": duplicate key '" + where() +
                                        "': expected each key once per object");
          }
        keys.back().push_back(k);
        path.back() = k;
        break;
      }
      default:
        break;
    }
    return true;
  };
  try {
    root = json::parse(text, check);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(source + ": malformed JSON: " + JsonMessage(e));
  } catch (const json::out_of_range& e) {  // e.g. 1e400: beyond the double range
    throw std::invalid_argument(source + ": " + where() + ": " + JsonMessage(e) +
                                ": expected a number within the double range (|x| < 1.8e308)");
  }
  try {
    CheckObject(root, "",
                {"description", "plant", "gains", "certificate", "compensation", "disturbance",
                 "bounds", "trajectory", "simulation", "uncertainty"});
    if (root.contains("description") && !root["description"].is_string())
      Fail("description", Show(root["description"]), "a string");
    if (!root.contains("plant")) Fail("plant", "missing", "an object with B and T");
    if (!root.contains("gains")) Fail("gains", "missing", "the scaled or physical gains");
    Plant plant;
    ParsePlant(root["plant"], plant);
    Scenario s = ScenarioWithDefaults(plant);
    s.source = source;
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
    if (root.contains("uncertainty")) s.uncertainty = ParseUncertainty(root["uncertainty"], s);
    ValidateScenario(s);  // the joint limits (work of a run); fields are checked as read
    return s;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(source + ": " + e.what());
  }
}

namespace {

// Closes a POSIX file descriptor on scope exit.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

// At most `limit` + 1 bytes of the file at `path`. A regular file is read to its end; a
// FIFO, pipe, socket or device is opened without blocking and read as data arrives, and a
// wait of kScenarioIdleSeconds with no data (a FIFO no one writes, a terminal) is an error,
// as is a device that never ends (it hits the size limit).
std::string ReadBounded(const std::string& path, std::size_t limit) {
  const Fd f{open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0)
    throw std::invalid_argument(path + ": cannot open scenario file for reading (" +
                                std::strerror(errno) + ")");
  struct stat st {};
  if (fstat(f.fd, &st) != 0 || S_ISDIR(st.st_mode))
    throw std::invalid_argument(path + ": a directory: expected a scenario file");
  const bool stream = !S_ISREG(st.st_mode);
  std::string text;
  char buf[1 << 16];
  while (text.size() <= limit) {
    if (stream) {
      pollfd p{f.fd, POLLIN, 0};
      const int ready = poll(&p, 1, static_cast<int>(kScenarioIdleSeconds * 1000));
      if (ready < 0 && errno == EINTR) continue;
      if (ready == 0)
        throw std::invalid_argument(
            path + ": no data for " + std::to_string(static_cast<int>(kScenarioIdleSeconds)) +
            " s (a FIFO or device no one writes): expected a scenario file or a stream that "
            "delivers one");
    }
    const ssize_t got = read(f.fd, buf, sizeof buf);
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (got < 0)
      throw std::invalid_argument(path + ": cannot read scenario file (" + std::strerror(errno) +
                                  ")");
    if (got == 0) break;  // end of file, or the last writer closed
    text.append(buf, static_cast<std::size_t>(got));
  }
  return text;
}

}  // namespace

Scenario LoadScenarioFile(const std::string& path) {
  // Read at most one byte more than the limit (a device like /dev/zero never ends).
  const std::string text = ReadBounded(path, kMaxScenarioBytes);
  if (text.size() > kMaxScenarioBytes)
    throw std::invalid_argument(path + ": larger than " + std::to_string(kMaxScenarioBytes) +
                                " bytes: expected a scenario file of at most that size");
  return ParseScenario(text, path);
}

}  // namespace adrcert
