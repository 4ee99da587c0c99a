#include "adrcert/numerics/run_control.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "adrcert/common/fields.h"
#include "common/check.h"

namespace adrcert {

std::string RunControl::Validate() const {
  if (!(max_seconds > 0.0))  // NaN, 0 and negative budgets; +infinity means none
    return "max_seconds = " + internal::Num(max_seconds) +
           ": expected a positive number of seconds";
  return {};
}

Deadline::Deadline(const RunControl& control)
    : control_(&control),
      start_(Clock::now()),
      last_report_(start_),
      bounded_(std::isfinite(control.max_seconds)) {}

bool Deadline::Passed() const {
  if (control_->cancel && control_->cancel()) return true;
  return bounded_ &&
         std::chrono::duration<double>(Clock::now() - start_).count() >= control_->max_seconds;
}

double Deadline::Remaining() const {
  if (!bounded_) return std::numeric_limits<double>::infinity();
  const double left =
      control_->max_seconds - std::chrono::duration<double>(Clock::now() - start_).count();
  return left > 0.0 ? left : 0.0;
}

void Deadline::Report(double done, double total) {
  if (!control_->progress) return;
  const Clock::time_point now = Clock::now();
  if (done < total && now - last_report_ < std::chrono::milliseconds(100)) return;
  last_report_ = now;
  control_->progress(done, total);
}

bool Completion::computed(std::string_view section) const {
  for (const std::string& s : not_computed)
    if (s == section) return false;
  return true;
}

bool Completion::cut(std::string_view section) const {
  return std::find(cut_short.begin(), cut_short.end(), section) != cut_short.end();
}

StageRunner::StageRunner(const RunControl& control, int total, Completion& completion)
    : deadline_(control), total_(total), completion_(&completion) {
  completion.budget_seconds = control.max_seconds;
}

bool StageRunner::Begin(std::initializer_list<const char*> sections) {
  deadline_.Report(done_, total_);
  ++done_;
  if (!deadline_.Passed()) return true;
  completion_->termination = Termination::kTimeLimit;
  for (const char* s : sections) completion_->not_computed.emplace_back(s);
  return false;
}

void StageRunner::Finish() { deadline_.Report(total_, total_); }

void StageRunner::CutShort(const char* section) {
  completion_->termination = Termination::kTimeLimit;
  completion_->cut_short.emplace_back(section);
}

std::function<bool()> StageRunner::Poll(const char* section) {
  auto cut = std::make_shared<bool>(false);
  return [this, section, cut] {
    if (!*cut && Passed()) {
      *cut = true;
      CutShort(section);
    }
    return *cut;
  };
}

}  // namespace adrcert
