// adrcert: command-line front end over the adrcert library (docs/cli.md).
// Exit codes: 0 done; 2 bad input (one line on stderr naming what is wrong).

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstring>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "adrcert/io/printable.h"
#include "adrcert/io/region_svg.h"
#include "adrcert/io/report.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/model/valid_ranges.h"
#include "adrcert/version.h"
#include "adrcert/workflows/bandwidth.h"
#include "adrcert/workflows/certify.h"
#include "adrcert/workflows/region.h"
#include "adrcert/workflows/scenario_models.h"
#include "adrcert/workflows/tune.h"
#include "adrcert/workflows/work_budget.h"

namespace {

constexpr int kExitBadInput = 2;

// The one table from library option fields (as the library's messages name them) to the
// CLI flags that set them. A message "<field> = …" or "<field>.<sub> = …" is reported
// under the flag.
struct FieldFlag {
  const char* field;
  const char* flag;
};
constexpr FieldFlag kFieldFlags[] = {
    // BandwidthOptions
    {"scan.lo", "--omega-min"},
    {"scan.hi", "--omega-max"},
    {"scan.points_per_decade", "--points-per-decade"},
    {"kappa", "--kappa"},
    // RegionOptions
    {"omega", "--omega"},
    {"threads", "--threads"},
    {"kappa_search", "--kappa-search"},
    {"sampled_robust", "--sampled-robust"},
};

// Rewrites the leading library field of a validation message as its CLI flag.
std::string AsFlagMessage(const std::string& message) {
  for (const FieldFlag& f : kFieldFlags) {
    const std::string field = f.field;
    if (message.rfind(field, 0) != 0 || message.size() == field.size()) continue;
    const char next = message[field.size()];
    if (next == ' ') return f.flag + message.substr(field.size());
    if (next == '.') return std::string(f.flag) + " " + message.substr(field.size() + 1);
  }
  return message;
}

// CLI11's failed conversion "Could not convert: --kappa = abc" as the CLI's other messages
// put it: "--kappa = abc: expected a number" (the option's type, looked up in the
// subcommand that was parsed, then in the top level). Other messages are kept as CLI11
// wrote them.
std::string ConversionMessage(CLI::App& app, const std::string& what) {
  const std::string prefix = "Could not convert: ";
  const std::size_t eq = what.find(" = ");
  if (what.rfind(prefix, 0) != 0 || eq == std::string::npos) return what;
  const std::string name = what.substr(prefix.size(), eq - prefix.size());
  const CLI::Option* option = nullptr;
  for (CLI::App* sub : app.get_subcommands())
    if (option == nullptr) option = sub->get_option_no_throw(name);
  if (option == nullptr) option = app.get_option_no_throw(name);
  if (option == nullptr) return what;
  const std::string type = option->get_type_name(), text = what.substr(eq + 3);
  // An integer's digits that do not fit an int (CLI11 reads INT options into int).
  const bool digits = text.find_first_of("0123456789") != std::string::npos &&
                      text.find_first_not_of("+-0123456789") == std::string::npos;
  const std::string expected = type == "FLOAT" ? "a number"
                               : type == "INT"
                                   ? (digits ? "an integer within ±2147483647" : "an integer")
                                   : "a value of type " + type;
  return what.substr(prefix.size()) + ": expected " + expected;
}

// Numerical warnings (inputs the verdicts may not resolve) go to stderr, one line each, so
// that --json output stays one object on stdout.
void PrintWarnings(const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "adrcert: warning: " << w << "\n";
}

// A failed write of a result (full disk, closed pipe): reported, exit code 1.
struct WriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The temporary files being written (one slot per output file: region writes --csv and
// --svg), removed by SIGINT / SIGTERM before the signal's default action
// (async-signal-safe: fixed buffers and unlink).
constexpr int kPartialSlots = 2;
char g_partial[kPartialSlots][4096] = {};
extern "C" void RemovePartialAndReraise(int sig) {
  for (auto& partial : g_partial)
    if (partial[0] != 0) unlink(partial);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

// An output file for --csv: checked for writability before the run (a bad path is bad
// input); written to a temporary file of its own in the target's directory (mkstemp:
// concurrent runs never share one) and renamed into place at the end, so that a failed or
// interrupted run never leaves a truncated file that looks complete, and every run that
// succeeds leaves a complete file. A symlink is followed (its target is written, the link
// stays); device and /proc paths (/dev/stdout, /dev/full) are written in place; the
// scenario file itself is refused.
class OutputFile {
 public:
  OutputFile(const std::string& path, const char* flag, const std::string& input = {})
      : path_(path) {
    if (path.empty()) return;
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!input.empty() && fs::exists(path, ec) && fs::equivalent(path, input, ec))
      throw std::invalid_argument(std::string(flag) + " = " + path +
                                  ": the scenario file itself: expected another path");
    const bool special = path.rfind("/dev/", 0) == 0 || path.rfind("/proc/", 0) == 0;
    direct_ = special || (fs::exists(path, ec) && !fs::is_regular_file(path, ec));
    if (direct_) {
      tmp_ = path;
      // A FIFO is opened only when someone reads it (a blocking open would wait forever):
      // a non-blocking open fails with ENXIO when no reader is there, and once it succeeds
      // the stream's own open cannot block; the probe closes after it.
      struct stat st {};
      int probe = -1;
      if (stat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode)) {
        probe = open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
        if (probe < 0)
          throw std::invalid_argument(std::string(flag) + " = " + path +
                                      ": a FIFO no one reads: expected a file, or a FIFO with "
                                      "a reader");
      }
      out_.open(tmp_, std::ios::binary | std::ios::trunc);
      if (probe >= 0) close(probe);
    } else {
      // A symlink (chain) is followed to its target, which may not exist yet.
      fs::path p = path;
      for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
        const fs::path link = fs::read_symlink(p, ec);
        if (ec) break;
        p = link.is_absolute() ? link : p.parent_path() / link;
      }
      if (p != fs::path(path)) target_ = p.lexically_normal().string();
      if (target_.empty()) target_ = path;
      std::string pattern = target_ + ".partial.XXXXXX";
      const int fd = mkstemp(pattern.data());
      if (fd >= 0) {
        close(fd);
        tmp_ = pattern;
        for (int k = 0; k < kPartialSlots && slot_ < 0; ++k)
          if (g_partial[k][0] == 0) slot_ = k;
        if (slot_ >= 0 && tmp_.size() < sizeof g_partial[slot_]) {
          std::memcpy(g_partial[slot_], tmp_.c_str(), tmp_.size() + 1);
          std::signal(SIGINT, RemovePartialAndReraise);
          std::signal(SIGTERM, RemovePartialAndReraise);
        }
        out_.open(tmp_, std::ios::binary | std::ios::trunc);
      }
    }
    if (!out_.is_open() || !out_)
      throw std::invalid_argument(std::string(flag) + " = " + path + ": cannot open for writing");
  }
  ~OutputFile() {
    if (out_.is_open()) out_.close();
    if (!committed_ && !direct_ && !tmp_.empty()) std::remove(tmp_.c_str());
    if (slot_ >= 0) g_partial[slot_][0] = 0;
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  [[nodiscard]] bool enabled() const { return !path_.empty(); }
  // Appends (buffered); a failed write is reported at once.
  void Append(const std::string& text) {
    out_ << text;
    if (!out_) throw WriteError("writing " + path_ + " failed (disk full or not writable)");
  }
  void Write(const std::string& text) {
    Append(text);
    Commit();
  }
  // Flushes, closes and moves the file into place (mkstemp made it 0600: the file gets the
  // mode a new file would, 0666 less the umask).
  void Commit() {
    out_.flush();
    if (!out_) throw WriteError("writing " + path_ + " failed (disk full or not writable)");
    out_.close();
    if (!direct_) {
      const mode_t mask = umask(0);
      umask(mask);
      chmod(tmp_.c_str(), 0666 & ~mask);
      if (std::rename(tmp_.c_str(), target_.c_str()) != 0)
        throw WriteError("renaming " + tmp_ + " to " + target_ + " failed");
      if (slot_ >= 0) g_partial[slot_][0] = 0;
    }
    committed_ = true;
  }

 private:
  std::string path_, tmp_, target_;
  std::ofstream out_;
  bool direct_ = false, committed_ = false;
  int slot_ = -1;  // this file's g_partial slot
};

// A number as the messages print it (10 significant digits).
std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

// What every long run shares: a --max-seconds budget, and a progress line on stderr when
// it is a terminal, the run has lasted over a second and --quiet is not given.
struct RunFlags {
  std::optional<double> max_seconds;
  bool quiet = false;
};

class ProgressLine {
 public:
  ProgressLine(const char* what, const char* unit, bool quiet)
      : what_(what), unit_(unit), enabled_(!quiet && isatty(STDERR_FILENO) != 0) {}
  ~ProgressLine() {
    if (drew_) std::fputc('\n', stderr);
  }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  // A RunControl for the library: the budget, and this line as its progress callback.
  adrcert::RunControl Control(const RunFlags& f) {
    adrcert::RunControl c;
    if (f.max_seconds) {
      if (!(*f.max_seconds > 0.0) || !std::isfinite(*f.max_seconds))
        throw std::invalid_argument("--max-seconds = " + Num(*f.max_seconds) +
                                    ": expected a positive number of seconds");
      c.max_seconds = *f.max_seconds;
    }
    if (enabled_) c.progress = [this](double done, double total) { Draw(done, total); };
    return c;
  }

 private:
  void Draw(double done, double total) {
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (secs < 1.0) return;
    std::fprintf(stderr, "\r%s: %.0f %% (%s of %s %s), %.1f s   ", what_,
                 total > 0 ? 100.0 * done / total : 0.0, Num(done).c_str(), Num(total).c_str(),
                 unit_, secs);
    drew_ = true;
  }
  const char *what_, *unit_;
  bool enabled_, drew_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

void AddRunFlags(CLI::App* cmd, RunFlags& f) {
  cmd->add_option("--max-seconds", f.max_seconds,
                  "wall-clock budget [s]: stop cleanly with status time_limit and the partial "
                  "result");
}

// certify and bandwidth: the budget is checked between their stages.
void AddStagedRunFlags(CLI::App* cmd, RunFlags& f) {
  cmd->add_option("--max-seconds", f.max_seconds,
                  "wall-clock budget [s], checked between stages: the stages not begun are "
                  "reported as not computed (termination time_limit)");
}

void ThrowIfInvalid(const std::string& err) {
  if (!err.empty()) throw std::invalid_argument(AsFlagMessage(err));
}

adrcert::Scenario Load(const std::string& path) {
  return path.empty() ? adrcert::DefaultScenario() : adrcert::LoadScenarioFile(path);
}

struct BandwidthFlags {
  std::optional<double> kappa;
  double omega_min = 1e-4, omega_max = 1e6;
  int points_per_decade = 40;
};

void AddBandwidthFlags(CLI::App* cmd, BandwidthFlags& f) {
  cmd->add_option("--kappa", f.kappa,
                  "relative controller bandwidth kappa (overrides the scenario)");
  cmd->add_option("--omega-min", f.omega_min, "lower end of the searched omega range [rad/s]")
      ->capture_default_str();
  cmd->add_option("--omega-max", f.omega_max, "upper end of the searched omega range [rad/s]")
      ->capture_default_str();
  cmd->add_option("--points-per-decade", f.points_per_decade, "scan density before bisection")
      ->capture_default_str();
}

int RunBandwidth(const std::string& path, const BandwidthFlags& f, const RunFlags& run,
                 bool as_json) {
  const adrcert::Scenario s = Load(path);
  ProgressLine progress("bandwidth", "stages", run.quiet);
  adrcert::BandwidthOptions opt;
  opt.control = progress.Control(run);
  opt.kappa = f.kappa;
  opt.scan.lo = f.omega_min;
  opt.scan.hi = f.omega_max;
  opt.scan.points_per_decade = f.points_per_decade;
  ThrowIfInvalid(opt.Validate());
  const adrcert::BandwidthSummary r = adrcert::Bandwidth(s, opt);
  PrintWarnings(r.warnings);
  std::cout << (as_json ? adrcert::BandwidthJson(s, r) + "\n" : adrcert::BandwidthText(s, r));
  return 0;
}

int RunCertify(const std::string& path, const RunFlags& run, bool as_json) {
  const adrcert::Scenario s = Load(path);
  ProgressLine progress("certify", "stages", run.quiet);
  const adrcert::CertifySummary r = adrcert::Certify(s, {progress.Control(run)});
  PrintWarnings(r.warnings);
  std::cout << (as_json ? adrcert::CertifyJson(s, r) + "\n" : adrcert::CertifyText(s, r));
  return 0;
}

// "LO:HI:N" → a log grid; errors name the flag.
adrcert::LogGrid ParseGrid(const std::string& text, const std::string& flag) {
  adrcert::LogGrid g;
  double lo = 0, hi = 0;
  int count = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%d%c", &lo, &hi, &count, &tail) != 3)
    throw std::invalid_argument(flag + " = " + text + ": expected LO:HI:N (e.g. 0.01:1000:64)");
  g.lo = lo;
  g.hi = hi;
  g.count = count;
  return g;
}

std::pair<double, double> ParseRange(const std::string& text, const std::string& flag) {
  double lo = 0, hi = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf%c", &lo, &hi, &tail) != 2)
    throw std::invalid_argument(flag + " = " + text + ": expected LO:HI with 0 < LO < HI");
  return {lo, hi};
}

struct RegionFlags {
  std::string omega = "0.01:1000:64", kappa = "0.001:10:64", csv, svg, kappa_search = "0.001:10";
  int threads = 2;
  bool no_margins = false;
  bool sampled_robust = false;
};

int RunRegion(const std::string& path, const RegionFlags& f, const RunFlags& run, bool as_json) {
  const adrcert::Scenario s = Load(path);
  adrcert::RegionOptions opt;
  opt.omega = ParseGrid(f.omega, "--omega");
  opt.kappa = ParseGrid(f.kappa, "--kappa");
  opt.threads = f.threads;
  opt.margins = !f.no_margins;
  opt.sampled_robust = f.sampled_robust;
  std::tie(opt.kappa_search_lo, opt.kappa_search_hi) = ParseRange(f.kappa_search, "--kappa-search");
  ThrowIfInvalid(opt.Validate());
  OutputFile csv(f.csv, "--csv", path);
  if (!f.csv.empty() && !f.svg.empty()) {
    std::error_code ec;
    if (f.csv == f.svg || std::filesystem::equivalent(f.csv, f.svg, ec))
      throw std::invalid_argument("--svg = " + f.svg + ": the --csv file too: expected another path");
  }
  OutputFile svg(f.svg, "--svg", path);
  adrcert::RegionSummary report;
  {
    ProgressLine progress("region", "kappa rows", run.quiet);
    opt.control = progress.Control(run);
    try {
      report = adrcert::Region(s, opt);
    } catch (const std::invalid_argument& e) {
      // The one scenario-dependent option: its message names the flag.
      const std::string m = e.what();
      if (m.rfind("sampled_robust ", 0) == 0) throw std::invalid_argument(AsFlagMessage(m));
      throw;
    }
  }
  if (csv.enabled()) csv.Write(adrcert::RegionCsv(report.map));
  if (svg.enabled()) svg.Write(adrcert::RegionSvg(s, report));
  std::cout << (as_json ? adrcert::RegionJson(s, report) + "\n" : adrcert::RegionText(s, report));
  return 0;
}

int RunSimulate(const std::string& path, const std::string& csv_path,
                std::optional<double> output_rate, const RunFlags& run, bool as_json) {
  adrcert::Scenario s = Load(path);
  if (output_rate) {
    if (!adrcert::ranges::kOutputRate.Accepts(*output_rate))
      throw std::invalid_argument("--output-rate = " + Num(*output_rate) + ": expected " +
                                  adrcert::ranges::kOutputRate.Expected());
    s.simulation.output_rate = *output_rate;
  }
  adrcert::CheckAxisBudget(s, adrcert::kMaxAxesSimulation, "simulate");
  adrcert::SimulationRequest req = adrcert::MakeSimulationRequest(s);
  OutputFile csv(csv_path, "--csv", path);
  if (csv.enabled()) {  // streamed: rows go to the file as they are computed
    csv.Append(adrcert::SimulateCsvHeader(adrcert::SimulationColumns(s.n())));
    req.row_sink = [&csv](double t, const std::vector<double>& row) {
      csv.Append(adrcert::SimulateCsvRow(t, row));
    };
  }
  adrcert::SimulationResult r;
  {
    ProgressLine progress("simulate", "s simulated", run.quiet);
    req.control = progress.Control(run);
    r = adrcert::Simulate(req);
  }
  if (csv.enabled()) csv.Commit();
  std::cout << (as_json ? adrcert::SimulateJson(s, r) + "\n" : adrcert::SimulateText(s, r));
  return 0;
}

int RunCrosscheck(const std::string& path, bool worst_case, const RunFlags& run, bool as_json) {
  const adrcert::Scenario s = Load(path);
  adrcert::CrosscheckSummary r;
  {
    ProgressLine progress("crosscheck simulation", "s simulated", run.quiet);
    r = adrcert::Crosscheck(s, {worst_case, progress.Control(run)});
  }
  PrintWarnings(r.warnings);
  std::cout << (as_json ? adrcert::CrosscheckJson(s, r) + "\n" : adrcert::CrosscheckText(s, r));
  return 0;
}

int RunTune(const std::string& path, const std::string& bound, const RunFlags& run, bool as_json) {
  const adrcert::Scenario s = Load(path);
  if (bound != "tight" && bound != "lyapunov")
    throw std::invalid_argument("--bound = " + bound + ": expected tight or lyapunov");
  const auto obj =
      bound == "tight" ? adrcert::TuneObjective::kTight : adrcert::TuneObjective::kLyapunov;
  adrcert::TuneSummary r;
  {
    ProgressLine progress("tune", "evaluations", run.quiet);
    r = adrcert::Tune(s, {obj, progress.Control(run)});
  }
  std::cout << (as_json ? adrcert::TuneJson(s, r, obj) + "\n" : adrcert::TuneText(s, r, obj));
  return 0;
}

// The part every subcommand shares: an optional SCENARIO path and --json.
struct CommandArgs {
  std::string path;
  bool json = false;
  RunFlags run;
};

CLI::App* AddCommand(CLI::App& app, const char* name, const char* description, CommandArgs& a) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->add_option("SCENARIO", a.path, "scenario JSON file (default: built-in)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--json", a.json, "print one JSON object on stdout");
  cmd->add_flag("--quiet", a.run.quiet, "no progress line on stderr");
  return cmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "adrcert: certify ADRC loops (extended state observer + PD law) on plants with "
      "first-order input lag u' = (v - u)/T.\nWithout a subcommand: `bandwidth` on the "
      "built-in default scenario (the paper's simulation plant)."};
  app.set_version_flag("--version", std::string("adrcert ") + adrcert::kVersion);
  bool top_json = false;
  app.add_flag("--json", top_json, "print one JSON object (default run)");

  CommandArgs certify_args;
  CLI::App* certify = AddCommand(
      app, "certify",
      "exact stability, both certificates and the error bounds at the scenario's (omega, kappa)",
      certify_args);
  AddStagedRunFlags(certify, certify_args.run);

  BandwidthFlags bw_flags;
  CommandArgs bandwidth_args;
  CLI::App* bandwidth = AddCommand(
      app, "bandwidth", "stable and certified observer bandwidths omega for the scenario's kappa",
      bandwidth_args);
  AddBandwidthFlags(bandwidth, bw_flags);
  AddStagedRunFlags(bandwidth, bandwidth_args.run);

  RegionFlags region_flags;
  CommandArgs region_args;
  CLI::App* region = AddCommand(
      app, "region", "map exact stability and both certificates over an (omega, kappa) grid",
      region_args);
  region->add_option("--omega", region_flags.omega, "log grid LO:HI:N of omega [rad/s]")
      ->capture_default_str();
  region->add_option("--kappa", region_flags.kappa, "log grid LO:HI:N of kappa")
      ->capture_default_str();
  region->add_option("--csv", region_flags.csv, "also write the grid as CSV to this file");
  region->add_option("--svg", region_flags.svg,
                     "also draw the map as an SVG picture into this file (docs/cli.md)");
  region->add_option("--threads", region_flags.threads, "worker threads")->capture_default_str();
  region->add_flag("--sampled-robust", region_flags.sampled_robust,
                   "also prove the sampled loop at every plant of the uncertainty box, per point "
                   "(sampled mode with an uncertainty box)");
  region->add_flag("--no-margins", region_flags.no_margins,
                   "skip the per-point optimized margins (the certified map stays; ~25x faster)");
  AddRunFlags(region, region_args.run);
  region
      ->add_option("--kappa-search", region_flags.kappa_search,
                   "kappa range LO:HI for the search of the best certified omega_max")
      ->capture_default_str();

  std::string sim_csv;
  std::optional<double> sim_rate;
  CommandArgs simulate_args;
  CLI::App* simulate = AddCommand(
      app, "simulate", "simulate the full nonlinear loop (continuous or sampled, per the scenario)",
      simulate_args);
  simulate->add_option("--csv", sim_csv,
                       "write the time series (t, xd, x1, x2, u, v, z1..z3, e1, e2 per axis) "
                       "at simulation.output_rate");
  simulate->add_option("--output-rate", sim_rate,
                       "CSV rate [Hz] (overrides simulation.output_rate, default 100)");
  AddRunFlags(simulate, simulate_args.run);

  bool cc_worst = false;
  CommandArgs crosscheck_args;
  CLI::App* crosscheck =
      AddCommand(app, "crosscheck",
                 "predicted bounds (Lyapunov, tight L1) against a simulation of the scenario",
                 crosscheck_args);
  crosscheck->add_flag(
      "--worst-case", cc_worst,
      "also drive the linear loop with the bang-bang input attaining the L1 bound");
  AddRunFlags(crosscheck, crosscheck_args.run);

  std::string tune_bound = "tight";
  CommandArgs tune_args;
  CLI::App* tune = AddCommand(
      app, "tune", "the certified (omega, kappa) minimizing a bound on the tracking error",
      tune_args);
  tune->add_option("--bound", tune_bound, "tight or lyapunov")->capture_default_str();
  AddRunFlags(tune, tune_args.run);

  // An empty value ("--kappa ''") is bad input, not "no value": CLI11 would leave an
  // optional unset and run on the scenario's own value without a word.
  const CLI::Validator non_empty(
      [](const std::string& v) {
        return v.empty() ? std::string("an empty string: expected a value") : std::string();
      },
      "");
  for (CLI::App* cmd : app.get_subcommands({}))
    for (CLI::Option* opt : cmd->get_options())
      if (opt->get_type_size() != 0 && !opt->get_positional()) opt->check(non_empty);
  for (CLI::Option* opt : app.get_options())
    if (opt->get_type_size() != 0 && !opt->get_positional()) opt->check(non_empty);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // An unknown argument is the error to report even where CLI11 first failed on what
    // followed it ("bandwidth --frob 1": the 1 taken for the scenario file).
    // ExtrasError joins its list from the back: reversed, they are named in the order given.
    const std::vector<std::string> extra = app.remaining(true);
    std::string message = e.what();
    if (!extra.empty())
      message = CLI::ExtrasError(std::vector<std::string>(extra.rbegin(), extra.rend())).what();
    else if (dynamic_cast<const CLI::ConversionError*>(&e) != nullptr)
      message = ConversionMessage(app, message);
    std::cerr << "adrcert: error: " << adrcert::Printable(message) << " (see adrcert --help)\n";
    return kExitBadInput;
  }

  auto run = [&]() -> int {
    if (certify->parsed())
      return RunCertify(certify_args.path, certify_args.run, certify_args.json || top_json);
    if (bandwidth->parsed())
      return RunBandwidth(bandwidth_args.path, bw_flags, bandwidth_args.run,
                          bandwidth_args.json || top_json);
    if (region->parsed())
      return RunRegion(region_args.path, region_flags, region_args.run,
                       region_args.json || top_json);
    if (simulate->parsed())
      return RunSimulate(simulate_args.path, sim_csv, sim_rate, simulate_args.run,
                         simulate_args.json || top_json);
    if (crosscheck->parsed())
      return RunCrosscheck(crosscheck_args.path, cc_worst, crosscheck_args.run,
                           crosscheck_args.json || top_json);
    if (tune->parsed())
      return RunTune(tune_args.path, tune_bound, tune_args.run, tune_args.json || top_json);
    return RunBandwidth("", BandwidthFlags{}, RunFlags{}, top_json);
  };
  try {
    const int rc = run();
    // Every result ends on stdout: a failed write (full device, closed pipe) is an error.
    std::cout.flush();
    if (!std::cout) throw WriteError("writing the result to standard output failed");
    return rc;
  } catch (const WriteError& e) {
    std::cerr << "adrcert: error: " << adrcert::Printable(e.what()) << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "adrcert: error: " << adrcert::Printable(e.what()) << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "adrcert: internal error: " << adrcert::Printable(e.what()) << "\n";
    return 1;
  }
}
