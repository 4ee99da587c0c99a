// The bad-input table: each row is one hostile or malformed input
// to build/bin/adrcert — a scenario file, CLI flags, a device — with the exit code and
// the first line of stderr it must give, run under a time and memory cap. Exit 2 rows must
// print exactly one line naming the field and nothing on stdout; exit 0 rows (budgets that
// stop cleanly) must print their partial-result status. The peak memory of every row is
// measured from the child's rusage.

#include <fcntl.h>
#include <gtest/gtest.h>

#include "adrcert/io/printable.h"

#include <cerrno>
#include <cstring>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

// Caps per row: generous for the sanitizer build (ASan's shadow memory, slower code; the
// sampled bound's work cap, sampled_bound_work_cap, takes ~20 s there and 0.5 s in Release),
// so that a loaded machine does not trip them: they catch a run away, not a slow run.
constexpr double kTimeCapSeconds = 120.0;
constexpr long kMemoryCapKiB = 1024 * 1024;  // 1 GiB

const std::string kPlant = R"("plant": {"B": 1, "T": 0.1})";
const std::string kGains = R"("gains": {"omega": 5, "kappa": 0.1})";
const std::string kBase = "{" + kPlant + ", " + kGains;

// A valid scenario with one more top-level member.
std::string With(const std::string& member) { return kBase + ", " + member + "}"; }

std::string Nested(int depth, const std::string& inner = "1") {
  return std::string(depth, '[') + inner + std::string(depth, ']');
}

// n axes, B = I (so only the axis budget can refuse it).
std::string Axes(int n) {
  std::string B = "[";
  for (int i = 0; i < n; ++i) {
    B += i ? ",[" : "[";
    for (int j = 0; j < n; ++j) B += std::string(j ? "," : "") + (i == j ? "1" : "0");
    B += "]";
  }
  B += "]";
  return R"({"plant": {"B": )" + B + R"(, "T": 0.1}, )" + kGains + "}";
}

struct Row {
  std::string name;
  std::string args;    ///< CLI arguments; "{file}" is replaced by the row's scenario file
  std::string file;    ///< scenario text (empty: no file written)
  int code;            ///< expected exit code
  std::string needle;  ///< expected in the first line of stderr (code ≠ 0) or in stdout
};

// gtest prints a row by its name (not as bytes).
void PrintTo(const Row& row, std::ostream* os) { *os << row.name; }

std::vector<Row> Rows() {
  const std::string deep = Nested(100000);
  const std::string sim =
      R"("simulation": {"mode": "sampled", "sample_rate": 1e4, "t_final": 2000})";
  return {
      // Crashes (stack overflow in recursive parsing): refused before parsing.
      {"deep_root", "certify {file}", deep, 2, "nested deeper than 64 levels"},
      {"deep_description", "certify {file}", With(R"("description": )" + deep), 2, "nested deeper"},
      {"deep_plant_B", "certify {file}", R"({"plant": {"B": )" + deep + R"(, "T": 0.1}})", 2,
       "nested deeper"},
      {"deep_plant_T", "certify {file}", R"({"plant": {"B": 1, "T": )" + deep + "}}", 2,
       "nested deeper"},
      {"deep_objects", "certify {file}", std::string(5000, '{') + "}", 2, "nested deeper"},
      // Exit codes.
      {"number_1e400", "certify {file}", R"({"plant": {"B": 1, "T": 1e400}, )" + kGains + "}", 2,
       "plant.T: number overflow"},
      {"six_bytes_81e810", "certify {file}", "81e810", 2, "<top level>"},
      {"top_level_array", "certify {file}", "[1, 2]", 2,
       "<top level> = [1,2]: expected a JSON object"},
      {"top_level_number", "certify {file}", "5", 2, "<top level> = 5"},
      {"empty_file", "certify {file}", " ", 2, "malformed JSON"},
      {"truncated", "certify {file}", kBase, 2, "malformed JSON"},
      {"nul_bytes", "certify {file}", std::string("{\0\0}", 4), 2, "malformed JSON"},
      {"flat_B_150000", "certify {file}",
       [] {
         std::string v = R"({"plant": {"B": [1)";
         for (int i = 1; i < 150000; ++i) v.append(",1");
         return v.append(R"(], "T": 0.1}, )").append(kGains).append("}");
       }(),
       2, "plant.B = an array of 150000 rows: expected at most 32 axes"},
      // Echoed input is escaped and cut: one line, no terminal control, bounded length.
      {"key_with_escape", "certify {file}", With(R"("ke\u001b[2Jy": 1)"), 2,
       "unknown key 'ke\\e[2Jy': expected one of"},
      {"key_with_newline", "certify {file}", With(R"("a\nb": 1)"), 2,
       "unknown key 'a\\nb': expected one of"},
      // (append, not operator+ on a temporary: GCC 12's -Wrestrict misfires on that)
      {"key_500k", "certify {file}", With(std::string("\"").append(500000, 'k').append("\": 1")), 2,
       "bytes cut ...]"},
      {"kappa_empty", "bandwidth {file} --kappa {empty}", With(R"("description": "x")"), 2,
       "--kappa: an empty string: expected a value"},
      {"csv_empty", "simulate {file} --csv {empty}", With(R"("description": "x")"), 2,
       "--csv: an empty string: expected a value"},
      {"valid_json_then_nul", "certify {file}", kBase + "}" + std::string(1, '\0') + "garbage", 2,
       "a NUL byte at offset"},
      {"invalid_utf8_string", "certify {file}", With("\"description\": \"\xff\xfe\""), 2,
       "malformed JSON"},
      {"json_flag_first", "--json certify", "", 0, "\"exact\""},
      // Duplicates and unknowns.
      {"duplicate_key", "certify {file}",
       R"({"plant": {"B": 1, "T": 0.1, "T": -1}, )" + kGains + "}", 2, "duplicate key 'plant.T'"},
      {"duplicate_top", "certify {file}", With(kGains.substr(0, kGains.size())), 2,
       "duplicate key 'gains'"},
      {"unknown_key", "certify {file}", With(R"("plnt": 1)"), 2, "unknown key 'plnt'"},
      // Ranges (model/valid_ranges.h): every numeric field outside its range.
      {"T_huge", "certify {file}", R"({"plant": {"B": 1, "T": 1e308}, )" + kGains + "}", 2,
       "plant.T = 1e+308: expected a number in [1e-09, 10000] [s]"},
      {"T_zero", "certify {file}", R"({"plant": {"B": 1, "T": 0}, )" + kGains + "}", 2,
       "plant.T = 0"},
      {"T_tiny", "certify {file}", R"({"plant": {"B": 1, "T": 1e-12}, )" + kGains + "}", 2,
       "plant.T = 1e-12"},
      {"B_huge", "certify {file}", R"({"plant": {"B": 1e308, "T": 0.1}, )" + kGains + "}", 2,
       "plant.B[0][0] = 1e+308: expected a number with |x| <= 100000000"},
      {"B_tiny", "certify {file}", R"({"plant": {"B": 1e-12, "T": 0.1}, )" + kGains + "}", 2,
       "plant.B = a matrix of norm 1e-12"},
      {"B_ill_conditioned", "bandwidth {file}",
       R"({"plant": {"B": [[1, 0], [0, 1e-10]], "T": [0.1, 0.1]}, )" + kGains + "}", 2,
       "plant.B = a matrix with condition number 1e+10"},
      {"B_model_huge", "certify {file}",
       R"({"plant": {"B": 1, "B_model": 1e9, "T": 0.1}, )" + kGains + "}", 2,
       "plant.B_model[0][0]"},
      {"omega_huge", "certify {file}",
       "{" + kPlant + R"(, "gains": {"omega": 1e99, "kappa": 0.1}})", 2,
       "gains.omega = 1e+99: expected a number in [1e-06, 1000000000] [rad/s]"},
      {"kappa_tiny", "certify {file}",
       "{" + kPlant + R"(, "gains": {"omega": 5, "kappa": 1e-140}})", 2,
       "gains.kappa = 1e-140: expected a number in [1e-06, 1000]"},
      {"scaled_gain_huge", "certify {file}",
       "{" + kPlant + R"(, "gains": {"omega": 5, "kappa": 0.1, "observer": [3e7, 3e7, 1]}})", 2,
       "gains.observer[0][0] = 30000000"},
      // In-range gains whose certificate equation is singular in double precision: named.
      {"controller_gains_stiff", "certify {file}",
       "{" + kPlant + R"(, "gains": {"omega": 5, "kappa": 0.1, "controller": [1e-6, 1e6]}})", 2,
       "gains.controller = [1e-06, 1000000]: expected gains whose slowest root (-1e-12)"},
      {"observer_gains_stiff", "bandwidth {file}",
       "{" + kPlant + R"(, "gains": {"omega": 5, "kappa": 0.1, "observer": [1e6, 1e6, 1e-6]}})", 2,
       "gains.observer = [1000000, 1000000, 1e-06]: expected gains whose slowest root"},
      {"physical_gain_huge", "certify {file}",
       "{" + kPlant + R"(, "gains": {"Kp": 1, "Kd": 2, "K1": 3, "K2": 3, "K3": 1e70}})", 2,
       "gains"},
      {"physical_scaled_out_of_range", "certify {file}",
       "{" + kPlant + R"(, "gains": {"Kp": 1, "Kd": 2, "K1": 3, "K2": 3e13, "K3": 1}})", 2,
       "gains.K2[0] = 3e+13: expected a gain whose scaled form K2/omega^2"},
      {"weight_entry_huge", "certify {file}", With(R"("certificate": {"Qc": [[1e13, 0], [0, 1]]})"),
       2, "certificate.Qc[0][0] = 1e+13"},
      {"weight_ill_conditioned", "certify {file}",
       With(R"("certificate": {"Qc": [[1e6, 0], [0, 1e-7]]})"), 2,
       "certificate.Qc = a matrix with condition number"},
      {"q_amplitude_huge", "crosscheck {file}",
       With(R"("disturbance": {"q": {"type": "sine", "amplitude": 1e308, "omega": 1}})"), 2,
       "disturbance.q.amplitude = 1e+308: expected a number with |x| <= 1e+15"},
      {"q_omega_huge", "certify {file}",
       With(R"("disturbance": {"q": {"type": "sine", "amplitude": 1, "omega": 1e10}})"), 2,
       "disturbance.q.omega = 1e+10"},
      {"q_phase_huge", "certify {file}",
       With(R"("disturbance": {"q": {"type": "sine", "amplitude": 1, "omega": 1, "phase": 1e7}})"),
       2, "disturbance.q.phase = 10000000: expected a number with |x| <= 1000000 [rad]"},
      {"friction_fc_huge", "certify {file}", With(R"("disturbance": {"friction": {"fc": 1e16}})"),
       2, "disturbance.friction.fc = 1e+16"},
      {"friction_fc_negative", "certify {file}", With(R"("disturbance": {"friction": {"fc": -1}})"),
       2, "disturbance.friction.fc = -1"},
      {"friction_paper_sign_not_bool", "certify {file}",
       With(R"("disturbance": {"friction": {"fc": 1, "paper_sign": 1}})"), 2,
       "disturbance.friction.paper_sign = 1"},
      {"uncertainty_scale_reversed", "certify {file}",
       With(R"("uncertainty": {"B_scale": [2, 1]})"), 2,
       "uncertainty.B_scale = [2,1]: expected [lo, hi] with lo <= hi"},
      {"uncertainty_scale_zero", "certify {file}", With(R"("uncertainty": {"B_scale": [0, 1]})"), 2,
       "uncertainty.B_scale[0] = 0"},
      {"uncertainty_scale_huge", "bandwidth {file}",
       With(R"("uncertainty": {"B_scale": [1, 1e9]})"), 2, "uncertainty.B_scale[1] = 1000000000"},
      {"uncertainty_T_negative", "certify {file}", With(R"("uncertainty": {"T": [-1, 0.1]})"), 2,
       "uncertainty.T[0] = -1"},
      {"uncertainty_T_zero_range", "certify {file}", With(R"("uncertainty": {"T": [0, 0]})"), 2,
       "uncertainty.T = [0, 0]"},
      {"uncertainty_T_string", "certify {file}", With(R"("uncertainty": {"T": "0.1"})"), 2,
       "uncertainty.T = \"0.1\""},
      {"uncertainty_unknown_key", "certify {file}", With(R"("uncertainty": {"s": [1, 2]})"), 2,
       "uncertainty.s"},
      {"uncertainty_not_object", "certify {file}", With(R"("uncertainty": [1, 2])"), 2,
       "uncertainty = [1,2]"},
      {"uncertainty_pairs_count", "certify {file}",
       With(R"("uncertainty": {"T": [[0, 0.1], [0, 0.1]]})"), 2,
       "uncertainty.T = [[0,0.1],[0,0.1]]: expected one [lo, hi] pair per axis (1)"},
      {"uncertainty_null_end", "certify {file}", With(R"("uncertainty": {"B_scale": [1, null]})"),
       2, "uncertainty.B_scale[1] = null"},
      {"uncertainty_wide_box_runs", "bandwidth {file}",
       With(R"("uncertainty": {"B_scale": [0.001, 1000], "T": [0, 10000]})"), 0, "robust"},
      {"friction_ft_huge", "certify {file}",
       With(R"("disturbance": {"friction": {"fc": 1, "ft": 1e10}})"), 2,
       "disturbance.friction.ft = 1e+10"},
      {"compensation_ft_zero", "certify {file}",
       With(R"("compensation": {"h_u": "reference", "fc": 1, "ft": 0})"), 2, "compensation.ft = 0"},
      {"bounds_huge", "certify {file}", With(R"("bounds": {"qt": 1e31})"), 2,
       "bounds.qt = 1e+31: expected a number in [0, 1e+30]"},
      {"trajectory_amplitude_huge", "certify {file}",
       With(R"("trajectory": {"type": "sine", "amplitude": 1e16, "omega": 1})"), 2,
       "trajectory.amplitude[0] = 1e+16"},
      {"trajectory_omega_huge", "certify {file}",
       With(R"("trajectory": {"type": "sine", "amplitude": 1, "omega": 1e10})"), 2,
       "trajectory.omega = 1e+10"},
      {"trajectory_duration_huge", "certify {file}",
       With(R"("trajectory": {"type": "rest_to_rest", "to": 1, "duration": 1e7})"), 2,
       "trajectory.duration[0] = 10000000"},
      {"t_final_huge", "simulate {file}", With(R"("simulation": {"t_final": 1e9})"), 2,
       "simulation.t_final = 1000000000: expected a number in [1e-06, 1000000] [s]"},
      {"rtol_tiny", "simulate {file}", With(R"("simulation": {"rtol": 1e-300})"), 2,
       "simulation.rtol = 1e-300: expected a number in [1e-13, 0.1]"},
      {"atol_tiny", "simulate {file}", With(R"("simulation": {"atol": 1e-300})"), 2,
       "simulation.atol = 1e-300"},
      {"output_rate_tiny", "simulate {file}", With(R"("simulation": {"output_rate": 1e-300})"), 2,
       "simulation.output_rate = 1e-300: expected a number in [1e-06, 10000000] [Hz]"},
      {"sample_rate_tiny", "simulate {file}",
       With(R"("simulation": {"mode": "sampled", "sample_rate": 1e-12})"), 2,
       "simulation.sample_rate = 1e-12"},
      {"noise_huge", "simulate {file}", With(R"("simulation": {"noise_std": 1e16})"), 2,
       "simulation.noise_std = 1e+16"},
      {"initial_huge", "simulate {file}", With(R"("simulation": {"initial": {"x1": 1e16}})"), 2,
       "simulation.initial.x1 = 1e+16"},
      {"divergence_threshold_small", "simulate {file}",
       With(R"("simulation": {"divergence_threshold": 0.5})"), 2,
       "simulation.divergence_threshold = 0.5"},
      {"encoder_bits_63", "simulate {file}", With(R"("simulation": {"encoder_bits": 63})"), 2,
       "simulation.encoder_bits = 63: expected an integer in [0, 62]"},
      {"substeps_1001", "simulate {file}", With(R"("simulation": {"substeps": 1001})"), 2,
       "simulation.substeps = 1001"},
      {"seed_negative", "simulate {file}", With(R"("simulation": {"seed": -1})"), 2,
       "simulation.seed = -1"},
      // Work budgets: refused with the reason, or stopped cleanly at --max-seconds.
      {"axes_17_crosscheck", "crosscheck {file}", Axes(17), 2,
       "17x17 matrix: expected at most 16 axes for crosscheck"},
      {"axes_17_region", "region {file}", Axes(17), 2,
       "17x17 matrix: expected at most 16 axes for region"},
      {"axes_17_tune", "tune {file}", Axes(17), 2,
       "17x17 matrix: expected at most 16 axes for tune"},
      {"axes_17_certify", "certify {file}", Axes(17), 2,
       "17x17 matrix: expected at most 16 axes for certify"},
      {"axes_50_bandwidth", "bandwidth {file}", Axes(50), 2,
       "50x50 matrix: expected at most 16 axes for bandwidth"},
      {"axes_200_certify", "certify {file}", Axes(200), 2,
       "200x200 matrix: expected at most 16 axes"},
      {"axes_40_simulate", "simulate {file}", Axes(40), 2,
       "40x40 matrix: expected at most 32 axes for simulate"},
      {"sampled_5e7", "simulate {file}",
       With(R"("simulation": {"mode": "sampled", "sample_rate": 5e7})"), 2,
       "expected t_final * sample_rate * substeps * axes <= 200000000 plant steps"},
      {"substeps_1e7_samples", "simulate {file}",
       With(R"("simulation": {"mode": "sampled", "sample_rate": 5e5, "substeps": 1000})"), 2,
       "plant steps"},
      {"continuous_fast_reference", "simulate {file}",
       With(R"("trajectory": {"type": "sine", "amplitude": 1, "omega": 1e8})"), 2,
       "(100000000 1/s from the reference frequency"},
      {"fast_reference_budget", "simulate --json --max-seconds 1 {file}",
       With(R"("trajectory": {"type": "sine", "amplitude": 1, "omega": 1e6})"), 0,
       "\"status\": \"time_limit\""},
      {"huge_friction_budget", "simulate --json --max-seconds 1 {file}",
       With(
           R"("disturbance": {"friction": {"fc": 1e6, "ft": 1e6}}, "simulation": {"t_final": 1e4})"),
       0, "\"status\""},
      {"long_sampled_budget", "simulate --max-seconds 1 {file}", With(sim), 0,
       "STOPPED at the time limit"},
      {"csv_streams", "simulate --max-seconds 2 --output-rate 450000 --csv /dev/null {file}",
       With(R"("simulation": {"t_final": 20})"), 0, "status:"},
      {"crosscheck_budget", "crosscheck --max-seconds 1 {file}", With(sim), 0, "not checked"},
      // A slow loop sampled fast: the sampled bound's l1 sums stop at their work cap.
      {"sampled_bound_work_cap", "crosscheck --json {file}",
       R"({"plant": {"B": 1, "T": 0.01}, "gains": {"omega": 1, "kappa": 0.05},
           "simulation": {"t_final": 1, "mode": "sampled", "sample_rate": 1e6}})",
       0, "\"peak_e1\": null"},
      // Every dimension of the work: stiffness, axes, simulated time, grid, output.
      {"friction_stiffness_max", "simulate {file}",
       With(R"("disturbance": {"friction": {"fc": 1e15, "ft": 1e9}})"), 2,
       "from the friction slope fc*ft"},
      {"compensation_stiffness", "simulate {file}",
       With(R"("compensation": {"h_u": "estimate", "fc": 1e3, "ft": 1e9})"), 2,
       "from the compensation's slope fc*ft"},
      {"axes_32_sampled_step_cap", "simulate {file}",
       [] {
         std::string s = Axes(32);
         s.pop_back();
         return s.append(R"(, "simulation": {"mode": "sampled", "sample_rate": 1e7}})");
       }(),
       2, "on 32 axes: expected t_final * sample_rate * substeps * axes <= 200000000"},
      {"t_final_1e6", "simulate {file}", With(R"("simulation": {"t_final": 1e6})"), 2,
       "simulation.t_final = 1000000: the continuous run needs about"},
      {"t_final_1e6_budget", "simulate --max-seconds 2 {file}",
       With(R"("simulation": {"t_final": 1e6})"), 0, "STOPPED at the time limit"},
      {"output_rate_1e7_without_csv", "simulate --output-rate 1e7 {file}",
       With(R"("simulation": {"t_final": 1})"), 0, "status: ok"},
      {"output_rate_1e7_csv", "simulate --output-rate 1e7 --csv /dev/null {file}",
       With(R"("description": "x")"), 2, "output values"},
      {"region_grid_max",
       "region --json --max-seconds 1 --omega 0.01:1000:4096 --kappa 0.001:10:4096", "", 2,
       "expected omega.count * kappa.count <= 1048576 grid points"},
      {"region_half_million_budget",
       "region --json --max-seconds 1 --omega 0.01:1000:1024 --kappa 0.001:10:512", "", 0,
       "\"status\": \"time_limit\""},
      {"fifo_no_writer", "certify {fifo}", "", 2, "no data for 10 s"},
      {"csv_fifo_no_reader", "simulate --csv {fifo}", "", 2, "a FIFO no one reads"},
      {"region_budget", "region --json --max-seconds 1 --omega 0.01:1000:256 --kappa 0.001:10:256",
       "", 0, "\"status\": \"time_limit\""},
      {"tune_budget", "tune --json --max-seconds 0.5", "", 0, "\"status\""},
      {"dev_zero", "certify /dev/zero", "", 2, "/dev/zero: larger than 1048576 bytes"},
      {"dev_urandom", "certify /dev/urandom", "", 2, "/dev/urandom: larger than 1048576 bytes"},
      {"large_file", "certify {file}",
       With("\"description\": \"" + std::string(2 << 20, 'x') + "\""), 2,
       "larger than 1048576 bytes"},
      // CLI flags.
      {"kappa_flag_tiny", "bandwidth --kappa 1e-140", "", 2, "--kappa = 1e-140"},
      {"kappa_flag_huge", "bandwidth --kappa 1e9", "", 2, "--kappa = 1000000000"},
      {"kappa_flag_text", "bandwidth --kappa abc", "", 2, "kappa"},
      {"omega_min_tiny", "bandwidth --omega-min 1e-9", "", 2, "--omega-min = 1e-09"},
      {"omega_max_huge", "bandwidth --omega-max 1e12", "", 2, "--omega-max = 1e+12"},
      {"points_per_decade_0", "bandwidth --points-per-decade 0", "", 2, "--points-per-decade"},
      {"region_omega_grid", "region --omega 1e-9:1:4", "", 2, "--omega lo = 1e-09"},
      {"region_kappa_grid", "region --kappa 1:1e5:4", "", 2, "--kappa hi = 100000"},
      {"region_grid_syntax", "region --omega 1:2", "", 2, "--omega = 1:2: expected LO:HI:N"},
      {"region_threads_0", "region --threads 0", "", 2, "--threads = 0"},
      {"region_kappa_search", "region --kappa-search 1e-9:1", "", 2, "--kappa-search lo = 1e-09"},
      {"max_seconds_zero", "simulate --max-seconds 0", "", 2, "--max-seconds = 0"},
      {"max_seconds_negative", "tune --max-seconds -1", "", 2, "--max-seconds = -1"},
      {"max_seconds_nan", "region --max-seconds nan", "", 2, "--max-seconds = nan"},
      {"output_rate_flag", "simulate --output-rate 1e-7", "", 2, "--output-rate = 1e-07"},
      {"output_rate_flag_huge", "simulate --output-rate 1e9", "", 2, "--output-rate = 1000000000"},
      {"bound_flag", "tune --bound quadratic", "", 2, "--bound = quadratic"},
      {"unknown_flag", "certify --bogus", "", 2, "bogus"},
      {"missing_file", "certify /nonexistent/s.json", "", 2, "/nonexistent/s.json"},
      {"directory_as_file", "certify /tmp", "", 2, "/tmp"},
      // Writes.
      {"csv_dev_full", "simulate --csv /dev/full", "", 1, "writing /dev/full failed"},
      {"csv_unwritable", "simulate --csv /nonexistent/x.csv", "", 2,
       "--csv = /nonexistent/x.csv: cannot open for writing"},
      {"region_csv_dev_full", "region --omega 1:10:2 --kappa 0.1:1:2 --csv /dev/full", "", 1,
       "writing /dev/full failed"},
  };
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

struct Outcome {
  int code = -1;
  bool timed_out = false;
  double seconds = 0.0;
  long max_rss_kib = 0;
  std::string out, err;
};

// Runs the CLI with `args` (stdin /dev/null, stdout and stderr to files), killing it past
// the time cap; the child's peak RSS from wait4.
Outcome RunCli(const std::vector<std::string>& args, const std::string& stem) {
  const std::string out = stem + "_stdout", err = stem + "_stderr";
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {  // no child: nothing to wait for or kill (kill(−1) would signal everything)
    ADD_FAILURE() << "fork failed: " << std::strerror(errno);
    return Outcome{};
  }
  if (pid == 0) {
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(in, 0);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<char*> argv;
    std::string cli = ADRCERT_CLI_PATH;
    argv.push_back(cli.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  Outcome r;
  int status = 0;
  rusage usage{};
  while (true) {
    const pid_t done = wait4(pid, &status, WNOHANG, &usage);
    if (done == pid) break;
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
        kTimeCapSeconds) {
      kill(pid, SIGKILL);
      wait4(pid, &status, 0, &usage);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.max_rss_kib = usage.ru_maxrss;
  r.out = Slurp(out);
  r.err = Slurp(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

class HostileInput : public ::testing::TestWithParam<Row> {};

TEST_P(HostileInput, HandledWithinCaps) {
  const Row& row = GetParam();
  const std::string stem =
      ::testing::TempDir() + "/adrcert_hostile_" + std::to_string(getpid()) + "_" + row.name;
  std::vector<std::string> args;
  const std::string file = stem + ".json";
  for (std::string a : Split(row.args)) {
    if (a == "{file}") a = file;
    if (a == "{empty}") a.clear();  // an empty argument ("--kappa ''")
    if (a == "{fifo}") {  // a FIFO no one writes or reads
      a = stem + ".fifo";
      std::filesystem::remove(a);
      EXPECT_EQ(mkfifo(a.c_str(), 0600), 0) << std::strerror(errno);
    }
    args.push_back(a);
  }
  if (!row.file.empty()) std::ofstream(file, std::ios::binary) << row.file;
  const Outcome r = RunCli(args, stem);
  std::filesystem::remove(file);
  std::filesystem::remove(stem + ".fifo");
  // ADRCERT_HOSTILE_REPORT=<file>: one line per row (name, seconds, peak RSS in KiB), for
  // the figures quoted in the closing note; the test itself prints nothing.
  if (const char* report = std::getenv("ADRCERT_HOSTILE_REPORT"))
    std::ofstream(report, std::ios::app)
        << row.name << " " << r.seconds << " " << r.max_rss_kib << "\n";
  ASSERT_FALSE(r.timed_out) << row.name << ": killed after " << kTimeCapSeconds << " s";
  EXPECT_LE(r.max_rss_kib, kMemoryCapKiB) << row.name << ": peak RSS " << r.max_rss_kib << " KiB";
  ASSERT_EQ(r.code, row.code) << row.name << "\nstderr: " << r.err.substr(0, 400);
  const std::string first = r.err.substr(0, r.err.find('\n'));
  if (row.code == 0) {
    EXPECT_NE(r.out.find(row.needle), std::string::npos) << row.name << "\n"
                                                         << r.out.substr(0, 600);
    return;
  }
  EXPECT_NE(first.find(row.needle), std::string::npos) << row.name << ": " << first;
  EXPECT_EQ(first.rfind("adrcert: error: ", 0), 0u) << first;
  if (row.code == 2) {
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << row.name << ": more than one line\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
  }
  if (row.args.find("nan") == std::string::npos) {  // no NaN printed unless it was the input
    EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
  }
}

INSTANTIATE_TEST_SUITE_P(Table, HostileInput, ::testing::ValuesIn(Rows()),
                         [](const ::testing::TestParamInfo<Row>& info) { return info.param.name; });

// Echoed text: control bytes escaped, long text cut on a character boundary with the cut
// length named, everything else unchanged.
TEST(Printable, EscapesControlBytesAndCutsLongText) {
  EXPECT_EQ(adrcert::Printable("a\nb\rc\td\x1b[2Je\x01\x7f"), "a\\nb\\rc\\td\\e[2Je\\x01\\x7f");
  EXPECT_EQ(adrcert::Printable("ω = 4 rad/s"), "ω = 4 rad/s");  // UTF-8 passes
  std::string long_text;
  for (int i = 0; i < 3000; ++i) long_text += "ω";  // 2 bytes a character
  const std::string cut = adrcert::Printable(long_text, 1001);
  EXPECT_LT(cut.size(), 1100u);
  EXPECT_NE(cut.find("bytes cut ...]"), std::string::npos);
  // No broken sequence: every byte of the cut text is part of a whole "ω" or ASCII.
  const std::size_t mark = cut.find(" [... ");
  ASSERT_NE(mark, std::string::npos);
  EXPECT_EQ(mark % 2, 0u);
  const std::string head = cut.substr(0, mark);
  for (std::size_t k = 0; k < head.size(); k += 2) EXPECT_EQ(head.substr(k, 2), "ω");
  const std::size_t n = std::stoul(cut.substr(mark + 6));
  EXPECT_EQ(head.size() + n + (cut.size() - cut.find("...] ") - 5), long_text.size());
}

}  // namespace
