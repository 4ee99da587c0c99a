#pragma once
/// @file run_control.h
/// A wall-clock budget, a progress callback and a cancellation hook for the long
/// computations (the simulator, `region`, `tune`, `crosscheck`). A run that reaches its budget stops at the next safe
/// point and says so in its status (RunStatus::kTimeLimit); what it computed so far is kept
/// and marked as partial. The library never prints: the CLI draws progress from the
/// callback.

#include <chrono>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

namespace adrcert {

/// Whether a budgeted run finished.
enum class RunStatus {
  kComplete,   ///< ran to its end.
  kTimeLimit,  ///< stopped at RunControl::max_seconds; results are partial.
};
/// "complete" / "time_limit".
std::string_view ToString(RunStatus s);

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

}  // namespace adrcert
