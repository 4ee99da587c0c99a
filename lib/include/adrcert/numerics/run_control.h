#pragma once
/// @file run_control.h
/// A wall-clock budget, a progress callback and a cancellation hook for the long
/// computations (the simulator, `region`, `tune`, `crosscheck`; `certify` and `bandwidth`
/// between their stages, StageRunner below). A run that reaches its budget stops at the next
/// safe point and says so in its termination (Termination::kTimeLimit,
/// common/outcome.h); what it computed so far is kept and marked as partial. The library never
/// prints: the CLI draws progress from the callback.

#include <chrono>
#include <functional>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "adrcert/common/outcome.h"

namespace adrcert {

struct RunControl {
  /// Wall-clock budget in seconds, > 0; infinity (default) = none.
  double max_seconds = std::numeric_limits<double>::infinity();
  /// Called with (units done, units total) as the run advances (κ rows, evaluations,
  /// simulated seconds in 1e-3 units …), at most every 1/10 s and from any thread, under
  /// the caller's lock where several threads report. May be empty.
  std::function<void(double done, double total)> progress;
  /// Polled with the deadline at the run's safe points (several times a second, from any
  /// thread): once it returns true the run stops there as at its budget — the same partial
  /// results, status kTimeLimit — and the caller, who asked for the stop, knows why (the
  /// Python module raises KeyboardInterrupt). Must be cheap and thread-safe. May be empty.
  std::function<bool()> cancel;
  /// Empty when valid, else "max_seconds = <v>: expected …".
  [[nodiscard]] std::string Validate() const;
};

/// The deadline of one run: started at construction.
class Deadline {
 public:
  explicit Deadline(const RunControl& control);
  /// True once the budget is spent (reads the steady clock) or the run is cancelled.
  [[nodiscard]] bool Passed() const;
  /// Seconds left (infinity without a budget, 0 when passed).
  [[nodiscard]] double Remaining() const;
  /// Forwards (done, total) to the control's callback, at most every 0.1 s (and always when
  /// done ≥ total).
  void Report(double done, double total);

 private:
  using Clock = std::chrono::steady_clock;
  const RunControl* control_;
  Clock::time_point start_, last_report_;
  bool bounded_;
};

/// What a workflow made of stages (Certify, Bandwidth) computed under its budget: the budget
/// is checked between stages, so a stage in progress runs to its end, and the stages not
/// begun are listed by their JSON keys ("optimized_certificate", "robust.exact", …). Their
/// members in the summary hold defaults, not answers; the reports print them as not
/// computed (JSON: null).
struct Completion {
  Termination termination = Termination::kComplete;
  /// The budget the run had [s] (infinity: none), and whether the workflow chose it (beyond
  /// 8 axes, workflows/work_budget.h) rather than the caller.
  double budget_seconds = std::numeric_limits<double>::infinity();
  bool budget_default = false;
  std::vector<std::string> not_computed;
  /// Sections whose stage began but stopped inside at the budget (the robust exact set's
  /// proof, polled between its coverings): their answers stand, labelled, with the parts not
  /// proved undecided.
  std::vector<std::string> cut_short;
  [[nodiscard]] bool computed(std::string_view section) const;
  /// Whether `section` is listed in cut_short.
  [[nodiscard]] bool cut(std::string_view section) const;
};

/// The stages of one workflow under one Deadline.
class StageRunner {
 public:
  /// `total`: the number of stages (the progress callback's units).
  StageRunner(const RunControl& control, int total, Completion& completion);
  /// Reports the stages done so far and returns true when `sections` may be computed; once
  /// the deadline has passed (or the run is cancelled) records them as not computed, sets
  /// kTimeLimit and returns false.
  bool Begin(std::initializer_list<const char*> sections);
  /// Reports every stage done.
  void Finish();
  /// Whether the budget is spent or the run cancelled (for a stage that polls inside).
  [[nodiscard]] bool Passed() const { return deadline_.Passed(); }
  /// Records `section` as cut short by the budget (sets kTimeLimit).
  void CutShort(const char* section);
  /// The poll of a stage that checks the budget inside (its options' `stop`): true once the
  /// budget is spent or the run cancelled, and the first such answer records `section` as cut
  /// short. Valid while the runner lives.
  [[nodiscard]] std::function<bool()> Poll(const char* section);

 private:
  Deadline deadline_;
  int total_, done_ = 0;
  Completion* completion_;
};

}  // namespace adrcert
