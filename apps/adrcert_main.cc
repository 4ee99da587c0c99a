// adrcert: command-line front end over the adrcert library (INTERFACES.md "Commands").
// Exit codes: 0 done; 2 bad input (one line on stderr naming what is wrong).

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include "adrcert/analysis.h"
#include "adrcert/report.h"
#include "adrcert/scenario.h"

namespace {

constexpr int kExitBadInput = 2;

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

int RunBandwidth(const std::string& path, const BandwidthFlags& f, bool as_json) {
  const adrcert::Scenario s = Load(path);
  adrcert::BandwidthOptions opt;
  opt.kappa = f.kappa;
  opt.scan.lo = f.omega_min;
  opt.scan.hi = f.omega_max;
  opt.scan.points_per_decade = f.points_per_decade;
  if (std::string err = opt.Validate(); !err.empty()) {
    // Name the CLI flag rather than the option struct field.
    if (err.rfind("omega range lo", 0) == 0)
      err = "--omega-min" + err.substr(14);
    else if (err.rfind("omega range hi", 0) == 0)
      err = "--omega-max" + err.substr(14);
    else if (err.rfind("points_per_decade", 0) == 0)
      err = "--points-per-decade" + err.substr(17);
    else if (err.rfind("kappa", 0) == 0)
      err = "--kappa" + err.substr(5);
    throw std::invalid_argument(err);
  }
  const adrcert::BandwidthResult r = adrcert::Bandwidth(s, opt);
  std::cout << (as_json ? adrcert::BandwidthJson(s, r) + "\n" : adrcert::BandwidthText(s, r));
  return 0;
}

int RunCertify(const std::string& path, bool as_json) {
  const adrcert::Scenario s = Load(path);
  const adrcert::CertifyResult r = adrcert::Certify(s);
  std::cout << (as_json ? adrcert::CertifyJson(s, r) + "\n" : adrcert::CertifyText(s, r));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "adrcert: certify ADRC loops (extended state observer + PD law) on plants with "
      "first-order input lag u' = (v - u)/T.\nWithout a subcommand: `bandwidth` on the "
      "built-in default scenario (the paper's simulation plant)."};
  app.set_version_flag("--version", "adrcert 0.1.0");
  bool top_json = false;
  app.add_flag("--json", top_json, "print one JSON object (default run)");

  std::string certify_path;
  bool certify_json = false;
  CLI::App* certify = app.add_subcommand(
      "certify",
      "exact stability and the paper's Q_Y1 certificate at the scenario's (omega, kappa)");
  certify->add_option("SCENARIO", certify_path, "scenario JSON file (default: built-in)")
      ->check(CLI::ExistingFile);
  certify->add_flag("--json", certify_json, "print one JSON object on stdout");

  std::string bw_path;
  bool bw_json = false;
  BandwidthFlags bw_flags;
  CLI::App* bandwidth = app.add_subcommand(
      "bandwidth", "stable and certified observer bandwidths omega for the scenario's kappa");
  bandwidth->add_option("SCENARIO", bw_path, "scenario JSON file (default: built-in)")
      ->check(CLI::ExistingFile);
  bandwidth->add_flag("--json", bw_json, "print one JSON object on stdout");
  AddBandwidthFlags(bandwidth, bw_flags);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "adrcert: error: " << e.what() << " (see adrcert --help)\n";
    return kExitBadInput;
  }

  try {
    if (certify->parsed()) return RunCertify(certify_path, certify_json);
    if (bandwidth->parsed()) return RunBandwidth(bw_path, bw_flags, bw_json);
    return RunBandwidth("", BandwidthFlags{}, top_json);
  } catch (const std::invalid_argument& e) {
    std::cerr << "adrcert: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "adrcert: internal error: " << e.what() << "\n";
    return 1;
  }
}
