// The Python package's extension `adrcert._core` (docs/python.md): the CLI's commands on
// scenario dicts or files, returning the CLI's --json keys as dicts (matrices and series as
// numpy arrays), and the building blocks (Lyapunov solves, spectral abscissa, Q_Y1, the
// certificate search, the tight bound) on numpy arrays. Scenarios are read by the library's
// scenario reader (io/scenario_json.h), the one set of field declarations; bad input raises
// ValueError with the CLI's message. Solves and simulations run without the GIL.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "adrcert/adrcert.h"
#include "adrcert/io/printable.h"
#include "adrcert/io/report.h"
#include "adrcert/version.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/crosscheck.h"
#include "adrcert/workflows/region.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/tune.h"
#include "adrcert/workflows/work_budget.h"
#include "python_json.h"

namespace adrcert_python {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// ---------------------------------------------------------------------------------------
// Arguments

// A scenario argument: a mapping (the JSON format as Python values), a path (str or
// os.PathLike) to a scenario file, or None for the built-in default (the CLI's without a
// SCENARIO). Either way the library's reader checks every field.
adrcert::Scenario ToScenario(const py::object& scenario) {
  if (scenario.is_none()) return adrcert::DefaultScenario();
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(scenario) || py::isinstance(scenario, os.attr("PathLike"))) {
    const std::string path = py::str(os.attr("fspath")(scenario)).cast<std::string>();
    return adrcert::LoadScenarioFile(path);
  }
  if (IsMapping(scenario)) return adrcert::ParseScenario(ToJson(scenario, "").dump(), "scenario");
  throw std::invalid_argument("scenario = " + py::repr(scenario).cast<std::string>().substr(0, 60) +
                              ": expected a dict (the scenario JSON) or a path to a scenario file");
}

// Any array-like (numpy array of any numeric dtype, nested lists) as a C-ordered float64
// array of `ndim` dimensions; `name` is the argument's name in messages.
py::array_t<double, py::array::c_style | py::array::forcecast> FloatArray(py::handle value,
                                                                          const char* name,
                                                                          int ndim) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  // The cast to float64 would keep a complex array's real part: refused instead.
  std::string kind;
  try {
    if (const py::array raw = py::array::ensure(value); raw && raw.dtype().kind() == 'c')
      kind = py::str(raw.dtype()).cast<std::string>();
  } catch (const py::error_already_set&) {
    PyErr_Clear();
  }
  if (!kind.empty())
    throw std::invalid_argument(std::string(name) + ": a complex array (dtype " + kind +
                                "): expected real numbers");
  Array a;
  try {
    a = Array::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a) {
    PyErr_Clear();
    throw std::invalid_argument(std::string(name) + " = " +
                                py::repr(value).cast<std::string>().substr(0, 60) +
                                ": expected a " + std::to_string(ndim) + "-D array of numbers");
  }
  if (a.ndim() != ndim)
    throw std::invalid_argument(std::string(name) + ": expected a " + std::to_string(ndim) +
                                "-D array, got " + std::to_string(a.ndim()) + " dimension(s)");
  return a;
}

// A float64 matrix with finite entries.
// The building blocks take matrices up to the loop matrix of kMaxAxesSimulation axes
// (6·32 = 192 rows): the dense O(m³) solvers then finish within about a second.
constexpr py::ssize_t kMaxBlockSize = 6 * adrcert::kMaxAxesSimulation;

MatrixXd ToMatrix(py::handle value, const char* name) {
  const auto a = FloatArray(value, name, 2);
  const auto rows = a.shape(0), cols = a.shape(1);
  if (rows > kMaxBlockSize || cols > kMaxBlockSize)
    throw std::invalid_argument(std::string(name) + ": a " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " matrix: expected at most " +
                                std::to_string(kMaxBlockSize) +
                                " rows and columns (the loop matrix of " +
                                std::to_string(adrcert::kMaxAxesSimulation) + " axes)");
  MatrixXd M(rows, cols);
  const auto v = a.unchecked<2>();
  for (py::ssize_t r = 0; r < rows; ++r)
    for (py::ssize_t c = 0; c < cols; ++c) {
      if (!std::isfinite(v(r, c)))
        throw std::invalid_argument(std::string(name) + "[" + std::to_string(r) + ", " +
                                    std::to_string(c) + "] = " + Num(v(r, c)) +
                                    ": expected a finite number");
      M(r, c) = v(r, c);
    }
  return M;
}

MatrixXd ToSquare(py::handle value, const char* name) {
  MatrixXd M = ToMatrix(value, name);
  if (M.rows() != M.cols() || M.rows() == 0)
    throw std::invalid_argument(std::string(name) + ": expected a non-empty square matrix, got " +
                                std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
  return M;
}

VectorXd ToVector(py::handle value, const char* name) {
  const auto a = FloatArray(value, name, 1);
  if (a.shape(0) > kMaxBlockSize)
    throw std::invalid_argument(std::string(name) + ": " + std::to_string(a.shape(0)) +
                                " entries: expected at most " + std::to_string(kMaxBlockSize));
  VectorXd x(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    if (!std::isfinite(a.at(i)))
      throw std::invalid_argument(std::string(name) + "[" + std::to_string(i) +
                                  "] = " + Num(a.at(i)) + ": expected a finite number");
    x(i) = a.at(i);
  }
  return x;
}

py::array_t<double> ToNumpy(const MatrixXd& M) {
  py::array_t<double> a({static_cast<py::ssize_t>(M.rows()), static_cast<py::ssize_t>(M.cols())});
  auto m = a.mutable_unchecked<2>();
  for (Eigen::Index r = 0; r < M.rows(); ++r)
    for (Eigen::Index c = 0; c < M.cols(); ++c) m(r, c) = M(r, c);
  return a;
}

py::array_t<double> ToNumpy(const VectorXd& x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  auto v = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < x.size(); ++i) v(i) = x(i);
  return a;
}

// The scenario's (ω, κ), overridden where given, each checked against its range.
void OverrideGains(adrcert::Scenario* s, std::optional<double> omega, std::optional<double> kappa) {
  if (omega) {
    if (!adrcert::ranges::kOmega.Accepts(*omega))
      throw std::invalid_argument("omega = " + Num(*omega) + ": expected " +
                                  adrcert::ranges::kOmega.Expected());
    s->gains.omega = *omega;
  }
  if (kappa) {
    if (!adrcert::ranges::kKappa.Accepts(*kappa))
      throw std::invalid_argument("kappa = " + Num(*kappa) + ": expected " +
                                  adrcert::ranges::kKappa.Expected());
    s->gains.kappa = *kappa;
  }
}

adrcert::RunControl Control(std::optional<double> max_seconds) {
  adrcert::RunControl c;
  if (max_seconds) {
    c.max_seconds = *max_seconds;
    const std::string err = c.Validate();
    if (!err.empty()) throw std::invalid_argument(err);
  }
  return c;
}

// Runs `work` — a long C++ call that polls `control` — on a worker thread while this
// thread, which holds Python's signal handlers, checks for signals every 50 ms. When a
// handler raises (Ctrl-C: KeyboardInterrupt) the control's cancel hook turns true, the
// worker stops at its next safe point (a few per second) and the exception propagates
// once the worker has returned; its partial result is dropped. Called with the GIL held.
template <class Work>
auto Interruptible(adrcert::RunControl& control, Work work) -> decltype(work()) {
  using Result = decltype(work());
  auto stop = std::make_shared<std::atomic<bool>>(false);
  control.cancel = [stop] { return stop->load(std::memory_order_relaxed); };
  std::packaged_task<Result()> task(std::move(work));
  std::future<Result> done = task.get_future();
  bool interrupted = false;
  {
    py::gil_scoped_release nogil;
    std::thread worker(std::move(task));
    while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {  // the handler's exception is now set
        interrupted = true;
        stop->store(true, std::memory_order_relaxed);
      }
    }
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  return done.get();  // the result (or none), or rethrows what the work threw (ValueError)
}

// The library's option field names as the keyword arguments that set them.
std::string AsKeywordMessage(const std::string& message) {
  static const std::pair<const char*, const char*> kMap[] = {
      {"scan.lo", "omega_min"},
      {"scan.hi", "omega_max"},
      {"scan.points_per_decade", "points_per_decade"}};
  for (const auto& [field, kw] : kMap) {
    const std::string f = field;
    if (message.rfind(f, 0) == 0 && message.size() > f.size() && message[f.size()] == ' ')
      return kw + message.substr(f.size());
  }
  return message;
}

void ThrowIfInvalid(const std::string& err) {
  if (!err.empty()) throw std::invalid_argument(AsKeywordMessage(err));
}

// Numerical warnings of a report go to Python's warnings (as the CLI's go to stderr).
void Warn(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, ("adrcert: " + w).c_str(), 2) != 0)
      throw py::error_already_set();
}

// A report's JSON object (io/report_json.h: the CLI's --json, before it is printed) as Python
// values.
py::object Report(const json& value, std::initializer_list<const char*> vector_keys = {}) {
  return ToPython(value, vector_keys);
}

// ---------------------------------------------------------------------------------------
// Commands

py::object Certify(const py::object& scenario, std::optional<double> max_seconds) {
  const adrcert::Scenario s = ToScenario(scenario);
  adrcert::CertifyOptions opt;
  opt.control = Control(max_seconds);
  json value;
  std::vector<std::string> warnings;
  Interruptible(opt.control, [&] {
    const adrcert::CertifySummary r = adrcert::Certify(s, opt);
    warnings = r.warnings;
    value = adrcert::CertifyValue(s, r);
  });
  Warn(warnings);
  return Report(value);
}

py::object Bandwidth(const py::object& scenario, std::optional<double> kappa, double omega_min,
                     double omega_max, int points_per_decade, std::optional<double> max_seconds) {
  const adrcert::Scenario s = ToScenario(scenario);
  adrcert::BandwidthOptions opt;
  opt.kappa = kappa;
  opt.scan.lo = omega_min;
  opt.scan.hi = omega_max;
  opt.scan.points_per_decade = points_per_decade;
  ThrowIfInvalid(opt.Validate());
  opt.control = Control(max_seconds);
  json value;
  std::vector<std::string> warnings;
  Interruptible(opt.control, [&] {
    const adrcert::BandwidthSummary r = adrcert::Bandwidth(s, opt);
    warnings = r.warnings;
    value = adrcert::BandwidthValue(s, r);
  });
  Warn(warnings);
  return Report(value);
}

adrcert::LogGrid ToGrid(const std::tuple<double, double, int>& t) {
  adrcert::LogGrid g;
  std::tie(g.lo, g.hi, g.count) = t;
  return g;
}

py::object Region(const py::object& scenario, const std::tuple<double, double, int>& omega,
                  const std::tuple<double, double, int>& kappa,
                  const std::tuple<double, double>& kappa_search, int threads, bool margins,
                  std::optional<double> max_seconds, bool sampled_robust) {
  const adrcert::Scenario s = ToScenario(scenario);
  adrcert::RegionOptions opt;
  opt.sampled_robust = sampled_robust;
  opt.omega = ToGrid(omega);
  opt.kappa = ToGrid(kappa);
  opt.threads = threads;
  opt.margins = margins;
  std::tie(opt.kappa_search_lo, opt.kappa_search_hi) = kappa_search;
  ThrowIfInvalid(opt.Validate());
  opt.control = Control(max_seconds);
  const json value =
      Interruptible(opt.control, [&] { return adrcert::RegionValue(s, adrcert::Region(s, opt)); });
  return Report(value, {"omega", "kappa"});
}

py::object Simulate(const py::object& scenario, bool record, std::optional<double> output_rate,
                    std::optional<double> max_seconds) {
  adrcert::Scenario s = ToScenario(scenario);
  if (output_rate) {
    if (!adrcert::ranges::kOutputRate.Accepts(*output_rate))
      throw std::invalid_argument("output_rate = " + Num(*output_rate) + ": expected " +
                                  adrcert::ranges::kOutputRate.Expected());
    s.simulation.output_rate = *output_rate;
  }
  adrcert::CheckAxisBudget(s, adrcert::kMaxAxesSimulation, "simulate");
  adrcert::SimulationRequest req = adrcert::MakeSimulationRequest(s);
  req.record = record;
  req.control = Control(max_seconds);
  adrcert::SimulationResult r;
  json value;
  Interruptible(req.control, [&] {
    r = adrcert::Simulate(req);
    value = adrcert::SimulateValue(s, r);
  });
  py::object out = Report(value);
  if (record) {
    const auto rows = static_cast<py::ssize_t>(r.rows.size());
    const auto cols = static_cast<py::ssize_t>(r.columns.size());
    py::array_t<double> times(rows), data({rows, cols});
    auto t = times.mutable_unchecked<1>();
    auto d = data.mutable_unchecked<2>();
    for (py::ssize_t i = 0; i < rows; ++i) {
      t(i) = r.times[static_cast<std::size_t>(i)];
      const std::vector<double>& row = r.rows[static_cast<std::size_t>(i)];
      for (py::ssize_t c = 0; c < cols; ++c) d(i, c) = row[static_cast<std::size_t>(c)];
    }
    out["times"] = times;
    out["rows"] = data;
    out["columns"] = py::cast(r.columns);
  }
  return out;
}

py::object Crosscheck(const py::object& scenario, bool worst_case,
                      std::optional<double> max_seconds) {
  const adrcert::Scenario s = ToScenario(scenario);
  adrcert::RunControl control = Control(max_seconds);
  json value;
  std::vector<std::string> warnings;
  Interruptible(control, [&] {
    const adrcert::CrosscheckSummary r = adrcert::Crosscheck(s, {worst_case, control});
    warnings = r.warnings;
    value = adrcert::CrosscheckValue(s, r);
  });
  Warn(warnings);
  return Report(value);
}

py::object Tune(const py::object& scenario, const std::string& bound,
                std::optional<double> max_seconds) {
  const adrcert::Scenario s = ToScenario(scenario);
  if (bound != "tight" && bound != "lyapunov")
    throw std::invalid_argument("bound = " + bound + ": expected tight or lyapunov");
  const auto obj =
      bound == "tight" ? adrcert::TuneObjective::kTight : adrcert::TuneObjective::kLyapunov;
  adrcert::RunControl control = Control(max_seconds);
  const json value = Interruptible(control, [&] {
    return adrcert::TuneValue(s, adrcert::Tune(s, {obj, control}), obj);
  });
  return Report(value);
}

py::object ScenarioEcho(const py::object& scenario) {
  const adrcert::Scenario s = ToScenario(scenario);
  adrcert::ValidateScenario(s);
  return Report(adrcert::ScenarioEchoValue(s));
}

// ---------------------------------------------------------------------------------------
// Building blocks

// One of the Lyapunov solvers on numpy arrays (the matrix named `name`, and Q).
template <class Solver>
py::array_t<double> SolveLyapunov(Solver solve, py::handle M, const char* name,
                                  const py::object& Q) {
  const MatrixXd m = ToSquare(M, name), q = ToSquare(Q, "Q");
  adrcert::LyapunovSolution sol;
  {
    py::gil_scoped_release nogil;
    sol = solve(m, q);
  }
  return ToNumpy(sol.P);
}

py::array_t<double> Lyapunov(const py::object& H, const py::object& Q) {
  return SolveLyapunov(&adrcert::SolveContinuousLyapunov, H, "H", Q);
}

py::array_t<double> DiscreteLyapunov(const py::object& A, const py::object& Q) {
  return SolveLyapunov(&adrcert::SolveDiscreteLyapunov, A, "A", Q);
}

double SpectralAbscissa(const py::object& A) {
  const MatrixXd a = ToSquare(A, "A");
  py::gil_scoped_release nogil;
  return adrcert::SpectralAbscissa(a);
}

std::string VerifyHurwitz(const py::object& A) {
  const MatrixXd a = ToSquare(A, "A");
  py::gil_scoped_release nogil;
  return std::string(adrcert::ToString(adrcert::VerifyHurwitz(a).decision));
}

adrcert::Scenario ScenarioAt(const py::object& scenario, std::optional<double> omega,
                             std::optional<double> kappa) {
  adrcert::Scenario s = ToScenario(scenario);
  OverrideGains(&s, omega, kappa);
  adrcert::ValidateScenario(s);
  return s;
}

py::array_t<double> LoopMatrix(const py::object& scenario, std::optional<double> omega,
                               std::optional<double> kappa) {
  const adrcert::Scenario s = ScenarioAt(scenario, omega, kappa);
  return ToNumpy(adrcert::InterconnectionMatrix(s.plant, s.physical(), s.compensation.w_c));
}

py::tuple ErrorDynamics(const py::object& scenario, std::optional<double> omega,
                        std::optional<double> kappa) {
  const adrcert::Scenario s = ScenarioAt(scenario, omega, kappa);
  return py::make_tuple(ToNumpy(adrcert::ErrorDynamicsMatrix(s.plant, s.physical())),
                        ToNumpy(adrcert::PeakInputMatrix(s.plant)));
}

py::tuple ScaledLyapunov(const py::object& scenario) {
  const adrcert::Scenario s = ToScenario(scenario);
  const adrcert::ScaledLyapunovPair p = adrcert::SolveScaledLyapunov(s.gains, s.weights);
  return py::make_tuple(ToNumpy(p.Pc), ToNumpy(p.Po));
}

py::array_t<double> QY1(const py::object& scenario, const py::object& Pc, const py::object& Po,
                        std::optional<double> omega, std::optional<double> kappa) {
  const adrcert::Scenario s = ScenarioAt(scenario, omega, kappa);
  const int n = s.n();
  MatrixXd pc, po;
  if (Pc.is_none() != Po.is_none())
    throw std::invalid_argument("Pc, Po: expected both or neither (the paper's P̄c, P̄o)");
  if (Pc.is_none()) {
    const adrcert::ScaledLyapunovPair p = adrcert::SolveScaledLyapunov(s.gains, s.weights);
    pc = p.Pc;
    po = p.Po;
  } else {
    pc = ToSquare(Pc, "Pc");
    po = ToSquare(Po, "Po");
    if (pc.rows() != 2 * n)
      throw std::invalid_argument("Pc: expected " + std::to_string(2 * n) + "x" +
                                  std::to_string(2 * n) + " (2n for n = " + std::to_string(n) +
                                  " axes), got " + std::to_string(pc.rows()) + "x" +
                                  std::to_string(pc.cols()));
    if (po.rows() != 3 * n)
      throw std::invalid_argument("Po: expected " + std::to_string(3 * n) + "x" +
                                  std::to_string(3 * n) + " (3n for n = " + std::to_string(n) +
                                  " axes), got " + std::to_string(po.rows()) + "x" +
                                  std::to_string(po.cols()));
    if (!pc.isApprox(pc.transpose(), 1e-12) || !po.isApprox(po.transpose(), 1e-12))
      throw std::invalid_argument("Pc, Po: expected symmetric matrices");
  }
  return ToNumpy(adrcert::QY1Matrix(s.plant, s.gains, pc, po));
}

py::object SearchCertificateAt(const py::object& scenario, std::optional<double> omega,
                               std::optional<double> kappa) {
  const adrcert::Scenario s = ScenarioAt(scenario, omega, kappa);
  adrcert::CheckAxisBudget(s, adrcert::kMaxAxesCertificate, "search_certificate");
  json value;
  {
    py::gil_scoped_release nogil;
    value = adrcert::OptimizedCertificateValue(adrcert::SearchCertificate(s.plant, s.gains));
  }
  return Report(value);
}

py::dict TightBound(const py::object& A, const py::object& G, const py::object& input_bounds,
                    std::optional<int> n) {
  const MatrixXd a = ToSquare(A, "A"), g = ToMatrix(G, "G");
  const VectorXd w = ToVector(input_bounds, "input_bounds");
  if (g.rows() != a.rows())
    throw std::invalid_argument("G: expected " + std::to_string(a.rows()) +
                                " rows (those of A), got " + std::to_string(g.rows()));
  if (w.size() != g.cols())
    throw std::invalid_argument("input_bounds: expected " + std::to_string(g.cols()) +
                                " entries (the columns of G), got " + std::to_string(w.size()));
  if ((w.array() < 0).any()) throw std::invalid_argument("input_bounds: expected entries >= 0");
  const int outputs = n.value_or(static_cast<int>(a.rows()));
  if (outputs < 1 || outputs > a.rows())
    throw std::invalid_argument("n = " + std::to_string(outputs) + ": expected 1 <= n <= " +
                                std::to_string(a.rows()) + " (the rows of A)");
  adrcert::ImpulseL1 l1;
  {
    py::gil_scoped_release nogil;
    l1 = adrcert::ComputeImpulseL1(a, g, outputs);
  }
  py::dict out;
  out["stable"] = l1.stable;
  out["converged"] = l1.converged;
  out["method"] = l1.method;
  out["horizon"] = l1.horizon;
  out["steps"] = l1.steps;
  const bool ok = l1.stable && l1.converged;
  out["norms"] = ok ? py::object(ToNumpy(l1.norms)) : py::none();
  out["peak"] = ok ? py::object(ToNumpy(VectorXd(l1.norms.topRows(outputs) * w))) : py::none();
  return out;
}

}  // namespace
}  // namespace adrcert_python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace adrcert_python;
  using py::arg;
  // Bad input is a ValueError whose message echoes the input escaped and cut, as the CLI's
  // (io/printable.h): a key holding ESC[2J must not clear the terminal of a traceback.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, adrcert::Printable(e.what()).c_str());
    }
  });
  m.doc() = R"doc(adrcert: certify ADRC loops (extended state observer + PD law) on plants with a
first-order input lag u' = (v - u)/T.

Commands (the CLI's subcommands). `scenario` is a dict in the scenario JSON format (numpy
arrays and scalars allowed wherever a JSON array or number goes), a path to a scenario
file, or None (default) for the built-in default scenario (the paper's simulation plant).
Each returns a dict with exactly the keys and numbers of the CLI's `--json` output;
matrices (arrays of number rows) come as 2-D float64 numpy arrays (null entries as NaN),
region's grids and axes too; the [lo, hi] interval lists stay lists (an open end is None).
Bad input raises ValueError with the CLI's message; numerical warnings are issued as
RuntimeWarning. The solves and simulations release the GIL, so threads run in parallel.

    certify(scenario)
    bandwidth(scenario, kappa=None, omega_min=1e-4, omega_max=1e6, points_per_decade=40)
    simulate(scenario, record=False, output_rate=None, max_seconds=None)
    crosscheck(scenario, worst_case=False, max_seconds=None)
    region(scenario, omega=(0.01, 1000, 64), kappa=(0.001, 10, 64),
           kappa_search=(0.001, 10), threads=2, margins=True, max_seconds=None,
           sampled_robust=False)
    tune(scenario, bound="tight", max_seconds=None)
    sweep(scenarios, command="bandwidth", client=None, chunk_size=None, progress=None,
          **options)                 many scenarios, serially or on a dask.distributed Client
    scenario(scenario)               the scenario as the reports echo it (validated)
    report(scenario, path=None, max_seconds=None)   the certification report (one HTML file)

Building blocks on numpy arrays:

    lyapunov(H, Q)                   P with H'P + PH = -Q (Bartels-Stewart)
    discrete_lyapunov(A, Q)          P with A'PA - P = -Q
    spectral_abscissa(A)             max Re eig(A)
    verify_hurwitz(A)                "stable" / "unstable" / "undecided" (proved)
    loop_matrix(scenario, omega=None, kappa=None)      the closed loop M, s' = M s (§3)
    error_dynamics(scenario, omega=None, kappa=None)   (A, G) of the error system (§2)
    scaled_lyapunov(scenario)        the paper's (Pc, Po) for the scenario's Qc, Qo (§5)
    qy1(scenario, Pc=None, Po=None, omega=None, kappa=None)   Q_Y1 (§6)
    search_certificate(scenario, omega=None, kappa=None)      the optimized certificate (§7)
    tight_bound(A, G, input_bounds, n=None)   L1 norms and the peak bound (§8)

Section numbers are those of docs/theory.md.)doc";
  m.attr("__version__") = adrcert::kVersion;

  m.def("certify", &Certify, arg("scenario") = py::none(), arg("max_seconds") = py::none(),
        R"doc(Exact stability, the paper's and the optimized certificates, the error bounds and
the robust analyses at the scenario's (omega, kappa): the dict of `adrcert certify --json`.
`max_seconds` is checked between stages and inside them (docs/cli.md, "Long runs"): the
stages not begun are None, listed in `not_computed`, those cut inside listed in `cut_short`,
with `termination` "time_limit". Beyond 8 axes (up to 16) the budget is 120 s unless
`max_seconds` gives one (`budget_seconds`, `budget_default`).)doc");
  m.def("bandwidth", &Bandwidth, arg("scenario") = py::none(), arg("kappa") = py::none(),
        arg("omega_min") = 1e-4, arg("omega_max") = 1e6, arg("points_per_decade") = 40,
        arg("max_seconds") = py::none(),
        R"doc(The stable and certified observer bandwidths omega for the scenario's kappa (or
`kappa`), searched in [omega_min, omega_max]: the dict of `adrcert bandwidth --json`
(`exact.omega_intervals`, `optimized_certificate.omega_intervals`, ... as [lo, hi] lists).
`max_seconds` is checked between and inside stages, and defaults beyond 8 axes, as for
`certify`.)doc");
  m.def("simulate", &Simulate, arg("scenario") = py::none(), arg("record") = false,
        arg("output_rate") = py::none(), arg("max_seconds") = py::none(),
        R"doc(Simulates the full nonlinear loop: the dict of `adrcert simulate --json`. With
record=True it also holds `times` (k,), `rows` (k, 10n) at simulation.output_rate (or
`output_rate` [Hz]) and `columns` (the row's names: xd, x1, x2, u, v, z1, z2, z3, e1, e2 per
axis, as in the CLI's CSV). `max_seconds` stops cleanly with status "time_limit".)doc");
  m.def("crosscheck", &Crosscheck, arg("scenario") = py::none(), arg("worst_case") = false,
        arg("max_seconds") = py::none(),
        R"doc(The predicted bounds (Lyapunov, tight L1) against a simulation: the dict of
`adrcert crosscheck --json` (predicted.*, simulated.*, ratios, sound).)doc");
  m.def("region", &Region, arg("scenario") = py::none(),
        arg("omega") = std::make_tuple(0.01, 1000.0, 64),
        arg("kappa") = std::make_tuple(0.001, 10.0, 64),
        arg("kappa_search") = std::make_tuple(0.001, 10.0), arg("threads") = 2,
        arg("margins") = true, arg("max_seconds") = py::none(), arg("sampled_robust") = false,
        R"doc(Maps exact stability and both certificates over a log grid omega = (lo, hi, n) x
kappa = (lo, hi, n): the dict of `adrcert region --json`, its axes `omega`, `kappa` as 1-D
and its grids (exact.spectral_abscissa, paper_certificate.lambda_min,
optimized_certificate.margin, ...) as 2-D numpy arrays indexed [kappa, omega], NaN where a
value does not apply. margins=False skips the per-point optimized margins (the certified
map, optimized_certificate.certified, stays: one SDP per kappa row). sampled_robust=True (sampled
mode with an uncertainty box) adds sampled.robust_exact, per point "proved", "refuted" or
"undecided" for the sampled loop at every plant of the box.)doc");
  m.def("tune", &Tune, arg("scenario") = py::none(), arg("bound") = "tight",
        arg("max_seconds") = py::none(),
        R"doc(The certified (omega, kappa) minimizing a bound ("tight" or "lyapunov") on the
tracking error: the dict of `adrcert tune --json`.)doc");
  m.def("scenario", &ScenarioEcho, arg("scenario") = py::none(),
        R"doc(Reads and validates a scenario (dict or path); returns it as every report echoes
it under "scenario" (gains in both forms, defaults filled in). Raises ValueError as the
commands do.)doc");

  m.def("lyapunov", &Lyapunov, arg("H"), arg("Q"),
        R"doc(The symmetric P solving H'P + PH = -Q (Bartels-Stewart on the real Schur form).
Raises ValueError when there is no unique solution (some eig_i + eig_j = 0) or Q is not
symmetric.)doc");
  m.def("discrete_lyapunov", &DiscreteLyapunov, arg("A"), arg("Q"),
        R"doc(The symmetric P solving A'PA - P = -Q (through the Cayley transform).)doc");
  m.def("spectral_abscissa", &SpectralAbscissa, arg("A"),
        R"doc(max Re eig(A) of the balanced matrix (floating point; verify_hurwitz proves the
sign).)doc");
  m.def("verify_hurwitz", &VerifyHurwitz, arg("A"),
        R"doc("stable" when every eigenvalue is proved to have Re < 0, "unstable" when one is
proved to have Re > 0, else "undecided" (Lyapunov inertia with rounding accounted for).)doc");
  m.def(
      "loop_matrix", &LoopMatrix, arg("scenario"), arg("omega") = py::none(),
      arg("kappa") = py::none(),
      R"doc(The 6n x 6n closed-loop matrix M of s' = M s, s = [x1; x2; z1; z2; z3; u] (docs/theory.md
§3) at the scenario's gains, or at (omega, kappa) with its K-bar.
spectral_abscissa(loop_matrix(s)) is certify's exact.spectral_abscissa.)doc");
  m.def("error_dynamics", &ErrorDynamics, arg("scenario"), arg("omega") = py::none(),
        arg("kappa") = py::none(),
        R"doc((A, G): the 6n x 6n error dynamics zeta' = A zeta + G w of docs/theory.md §2 and its
input matrix for w = [xd'''; z3'] (the inputs of tight_bound).)doc");
  m.def("scaled_lyapunov", &ScaledLyapunov, arg("scenario"),
        R"doc((Pc, Po): the paper's P-bar_c, P-bar_o for the scenario's K-bar and weights Qc,
Qo (docs/theory.md §5; independent of omega and kappa).)doc");
  m.def("qy1", &QY1, arg("scenario"), arg("Pc") = py::none(), arg("Po") = py::none(),
        arg("omega") = py::none(), arg("kappa") = py::none(),
        R"doc(Q_Y1 (docs/theory.md §6) for symmetric Pc (2n x 2n), Po (3n x 3n), by default the
paper's; the loop is certified when Q_Y1 is positive definite.)doc");
  m.def(
      "search_certificate", &SearchCertificateAt, arg("scenario"), arg("omega") = py::none(),
      arg("kappa") = py::none(),
      R"doc(The margin-optimal block-diagonal certificate (docs/theory.md §7) at the scenario's (or
the given) omega, kappa: the dict certify reports as "optimized_certificate" (status,
certified, margin, Pc, Po, QY1, T_cert, ...). Every certificate is re-verified.)doc");
  m.def("tight_bound", &TightBound, arg("A"), arg("G"), arg("input_bounds"), arg("n") = py::none(),
        R"doc(For x' = A x + G w with |w_j(t)| <= input_bounds[j]: `norms` (rows(A) x cols(G))
the L1 norms of the impulse responses and `peak` (the first n outputs, default all) the
tight peak bound sum_j norms[i, j] * input_bounds[j] (docs/theory.md §8). None unless A is proved
Hurwitz (`stable`) and the integration reached its horizon (`converged`). With
error_dynamics(s) the first n rows are e1.)doc");
}
