#pragma once
// Internal: checks the values of a struct's declared fields (model/fields.h) against their
// rules, for settings set from code rather than read from a file. Not installed.

#include <Eigen/Core>
#include <array>
#include <string>

#include "adrcert/common/fields.h"
#include "common/check.h"

namespace adrcert::internal {

/// The first field whose value its rule rejects, as "<path>.<name> = <value>: expected …";
/// per-axis vectors must have n entries (or none, "not given").
class FieldValidator {
 public:
  FieldValidator(std::string path, int n) : path_(std::move(path)), n_(n) {}

  template <class S>
  static std::string Check(S settings, const std::string& path, int n) {
    FieldValidator v(path, n);
    settings.Serialize(&v);
    return v.error_;
  }

  void Visit(const char* name, double* x, NumberRule rule) {
    if (error_.empty() && !rule.Accepts(*x))
      error_ = Path(name) + " = " + Num(*x) + ": expected " + rule.Expected();
  }
  void Visit(const char* name, Eigen::VectorXd* x, NumberRule rule) {
    if (!error_.empty()) return;
    if (x->size() != 0 && x->size() != n_) {
      error_ = Path(name) + ": expected " + std::to_string(n_) + " entries";
      return;
    }
    for (Eigen::Index i = 0; i < x->size() && error_.empty(); ++i)
      if (!rule.Accepts((*x)[i]))
        error_ = Path(name) + "[" + std::to_string(i) + "] = " + Num((*x)[i]) + ": expected " +
                 rule.Expected();
  }
  template <class I>
  void Visit(const char* name, I* x, IntegerRule rule) {
    if (error_.empty() && !rule.Accepts(static_cast<long long>(*x)))
      error_ = Path(name) + " = " + std::to_string(*x) + ": expected " + rule.Expected();
  }
  void Visit(const char*, bool*) {}
  template <class E, std::size_t N>
  void Visit(const char* name, E* x, const std::array<EnumName<E>, N>& names) {
    if (error_.empty() && *NameOf(*x, names) == '\0')
      error_ = Path(name) + " = " + std::to_string(static_cast<int>(*x)) +
               ": expected one of the enumerated values";
  }
  template <class F>
  void Nested(const char* name, F&& visit) {
    FieldValidator inner(Path(name), n_);
    visit(&inner);
    if (error_.empty()) error_ = inner.error_;
  }

 private:
  [[nodiscard]] std::string Path(const char* name) const {
    return path_.empty() ? std::string(name) : path_ + "." + name;
  }
  std::string path_;
  int n_;
  std::string error_;
};

}  // namespace adrcert::internal
