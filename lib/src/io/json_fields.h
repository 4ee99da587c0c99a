#pragma once
// Internal: reading and writing the JSON of the scenario format (docs/json.md), the value
// helpers of the reader and the field archives that read and write a struct's declared
// fields (model/fields.h). Not installed.

#include <Eigen/Core>
#include <array>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "adrcert/common/fields.h"
#include "common/check.h"

namespace adrcert::internal {

using json = nlohmann::json;

/// A JSON value as shown in messages (at most 60 characters).
std::string Show(const json& j);
/// "path.key", or "key" at the root.
std::string Sub(const std::string& path, const std::string& key);
/// Throws unless j is an object whose keys are all in `allowed`.
void CheckObject(const json& j, const std::string& path, const std::vector<std::string>& allowed);
void CheckObject(const json& j, const std::string& path,
                 std::initializer_list<const char*> allowed);

double ReadNumber(const json& j, const std::string& path, NumberRule rule = NumberRule::Finite());
bool ReadBool(const json& j, const std::string& path);
long long ReadInteger(const json& j, const std::string& path, IntegerRule rule);
std::string ReadChoice(const json& j, const std::string& path,
                       const std::vector<std::string>& choices);
/// A per-axis vector: an array of n numbers, or one number used for every axis.
Eigen::VectorXd ReadAxisVector(const json& j, const std::string& path, int n,
                               NumberRule rule = NumberRule::Finite());
/// A matrix: an array of rows; a plain number is accepted for a 1x1 matrix.
Eigen::MatrixXd ReadMatrix(const json& j, const std::string& path, int rows);

// NaN never leaves the library: a non-finite number becomes null.
json JsonNumber(double x);
json JsonVector(const Eigen::VectorXd& v);
json JsonMatrix(const Eigen::MatrixXd& M);  ///< null when empty.

/// Collects the field names of a struct (for the unknown-key check).
class FieldNames {
 public:
  template <class T, class R>
  void Visit(const char* name, T*, const R&) {
    names_.emplace_back(name);
  }
  template <class T>
  void Visit(const char* name, T*) {
    names_.emplace_back(name);
  }
  template <class F>
  void Nested(const char* name, F&&) {
    names_.emplace_back(name);
  }
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }

 private:
  std::vector<std::string> names_;
};

/// Reads the declared fields from a JSON object: each one present is read and checked
/// against its rule; absent ones keep their value. Unknown keys are an error.
class JsonFieldReader {
 public:
  JsonFieldReader(const json& j, std::string path, int n) : j_(j), path_(std::move(path)), n_(n) {}

  template <class S>
  static void Read(const json& j, const std::string& path, int n, S* settings) {
    FieldNames names;
    settings->Serialize(&names);
    CheckObject(j, path, names.names());
    JsonFieldReader reader(j, path, n);
    settings->Serialize(&reader);
  }

  void Visit(const char* name, double* x, NumberRule rule) {
    if (j_.contains(name)) *x = ReadNumber(j_[name], Sub(path_, name), rule);
  }
  void Visit(const char* name, Eigen::VectorXd* x, NumberRule rule) {
    if (j_.contains(name)) *x = ReadAxisVector(j_[name], Sub(path_, name), n_, rule);
  }
  void Visit(const char* name, int* x, IntegerRule rule) {
    if (j_.contains(name)) *x = static_cast<int>(ReadInteger(j_[name], Sub(path_, name), rule));
  }
  void Visit(const char* name, unsigned* x, IntegerRule rule) {
    if (j_.contains(name))
      *x = static_cast<unsigned>(ReadInteger(j_[name], Sub(path_, name), rule));
  }
  void Visit(const char* name, bool* x) {
    if (j_.contains(name)) *x = ReadBool(j_[name], Sub(path_, name));
  }
  template <class E, std::size_t N>
  void Visit(const char* name, E* x, const std::array<EnumName<E>, N>& names) {
    if (!j_.contains(name)) return;
    std::vector<std::string> choices;
    for (const EnumName<E>& e : names) choices.emplace_back(e.name);
    const std::string s = ReadChoice(j_[name], Sub(path_, name), choices);
    for (const EnumName<E>& e : names)
      if (s == e.name) *x = e.value;
  }
  template <class F>
  void Nested(const char* name, F&& visit) {
    if (!j_.contains(name)) return;
    const std::string path = Sub(path_, name);
    FieldNames names;
    visit(&names);
    CheckObject(j_[name], path, names.names());
    JsonFieldReader inner(j_[name], path, n_);
    visit(&inner);
  }

 private:
  const json& j_;
  std::string path_;
  int n_;
};

/// Writes the declared fields into a JSON object (the reader's format; enums by name).
class JsonFieldWriter {
 public:
  template <class S>
  static json Write(S settings) {
    JsonFieldWriter w;
    settings.Serialize(&w);
    return w.j_;
  }
  void Visit(const char* name, double* x, NumberRule) { j_[name] = JsonNumber(*x); }
  void Visit(const char* name, Eigen::VectorXd* x, NumberRule) { j_[name] = JsonVector(*x); }
  void Visit(const char* name, int* x, IntegerRule) { j_[name] = *x; }
  void Visit(const char* name, unsigned* x, IntegerRule) { j_[name] = *x; }
  void Visit(const char* name, bool* x) { j_[name] = *x; }
  template <class E, std::size_t N>
  void Visit(const char* name, E* x, const std::array<EnumName<E>, N>& names) {
    j_[name] = NameOf(*x, names);
  }
  template <class F>
  void Nested(const char* name, F&& visit) {
    JsonFieldWriter inner;
    visit(&inner);
    j_[name] = inner.j_;
  }

 private:
  json j_ = json::object();
};

}  // namespace adrcert::internal
