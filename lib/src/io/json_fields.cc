#include "json_fields.h"

#include <stdexcept>

namespace adrcert::internal {

std::string Show(const json& j) {
  std::string s = j.dump(-1, ' ', false, json::error_handler_t::replace);
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

std::string Sub(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

namespace {
std::string Join(const std::vector<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}
}  // namespace

void CheckObject(const json& j, const std::string& path, const std::vector<std::string>& allowed) {
  if (!j.is_object())  // the file's top level has no path: it is named as such
    Fail(path.empty() ? "<top level>" : path, Show(j),
         "a JSON object with keys from {" + Join(allowed) + "}");
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const std::string& k : allowed) ok = ok || it.key() == k;
    if (!ok)
      throw std::invalid_argument("unknown key '" + Sub(path, it.key()) + "': expected one of {" +
                                  Join(allowed) + "}");
  }
}

void CheckObject(const json& j, const std::string& path,
                 std::initializer_list<const char*> allowed) {
  CheckObject(j, path, std::vector<std::string>(allowed.begin(), allowed.end()));
}

double ReadNumber(const json& j, const std::string& path, NumberRule rule) {
  if (!j.is_number()) Fail(path, Show(j), "a number");
  const double x = j.get<double>();
  if (!std::isfinite(x)) Fail(path, Show(j), "a finite number");
  if (!rule.Accepts(x)) Fail(path, Num(x), rule.Expected());
  return x;
}

bool ReadBool(const json& j, const std::string& path) {
  if (!j.is_boolean()) Fail(path, Show(j), "true or false");
  return j.get<bool>();
}

long long ReadInteger(const json& j, const std::string& path, IntegerRule rule) {
  if (!j.is_number_integer()) Fail(path, Show(j), rule.Expected());
  const long long x = j.get<long long>();
  if (!rule.Accepts(x)) Fail(path, Show(j), rule.Expected());
  return x;
}

std::string ReadChoice(const json& j, const std::string& path,
                       const std::vector<std::string>& choices) {
  if (!j.is_string()) Fail(path, Show(j), "one of the strings {" + Join(choices) + "}");
  const std::string s = j.get<std::string>();
  for (const std::string& c : choices)
    if (s == c) return s;
  Fail(path, "\"" + s + "\"", "one of {" + Join(choices) + "}");
}

Eigen::VectorXd ReadAxisVector(const json& j, const std::string& path, int n, NumberRule rule) {
  if (j.is_number()) return Eigen::VectorXd::Constant(n, ReadNumber(j, path, rule));
  if (!j.is_array())
    Fail(path, Show(j), "a number or an array of " + std::to_string(n) + " numbers (per axis)");
  if (static_cast<int>(j.size()) != n)
    Fail(path, "an array of length " + std::to_string(j.size()),
         "length " + std::to_string(n) + " (one entry per axis)");
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = ReadNumber(j[i], path + "[" + std::to_string(i) + "]", rule);
  return v;
}

Eigen::MatrixXd ReadMatrix(const json& j, const std::string& path, int rows) {
  if (j.is_number() && rows == 1) return Eigen::MatrixXd::Constant(1, 1, ReadNumber(j, path));
  const std::string expected =
      "an array of " + std::to_string(rows) + " rows of " + std::to_string(rows) + " numbers";
  if (!j.is_array()) Fail(path, Show(j), expected);
  if (static_cast<int>(j.size()) != rows)
    Fail(path, "an array of " + std::to_string(j.size()) + " rows", expected);
  Eigen::MatrixXd M(rows, rows);
  for (int r = 0; r < rows; ++r) {
    const json& row = j[r];
    const std::string rp = path + "[" + std::to_string(r) + "]";
    if (!row.is_array() || static_cast<int>(row.size()) != rows)
      Fail(rp, Show(row), "a row of " + std::to_string(rows) + " numbers");
    for (int c = 0; c < rows; ++c) M(r, c) = ReadNumber(row[c], rp + "[" + std::to_string(c) + "]");
  }
  return M;
}

json JsonNumber(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json JsonVector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(JsonNumber(v[i]));
  return a;
}

json JsonMatrix(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return nullptr;
  json a = json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    json row = json::array();
    for (Eigen::Index c = 0; c < M.cols(); ++c) row.push_back(JsonNumber(M(r, c)));
    a.push_back(row);
  }
  return a;
}

}  // namespace adrcert::internal
