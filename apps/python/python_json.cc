#include "python_json.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "adrcert/io/scenario_json.h"

namespace adrcert_python {

namespace {

std::string Item(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string Key(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string Where(const std::string& path) { return path.empty() ? "scenario" : path; }

// A str as UTF-8; one UTF-8 cannot encode (a lone surrogate) is bad input, named by `where`
// and shown by ascii() (escaped).
std::string Utf8(py::handle h, const std::string& where) {
  Py_ssize_t size = 0;
  if (const char* p = PyUnicode_AsUTF8AndSize(h.ptr(), &size)) return std::string(p, size);
  PyErr_Clear();
  std::string shown = "?";
  if (PyObject* a = PyObject_ASCII(h.ptr())) {
    shown = py::reinterpret_steal<py::str>(a).cast<std::string>().substr(0, 60);
  } else {
    PyErr_Clear();
  }
  throw std::invalid_argument(where + " " + shown +
                              ": expected a str that UTF-8 can encode (no lone surrogates)");
}

json ToJsonAt(py::handle h, const std::string& path, int depth) {
  if (depth > adrcert::kMaxScenarioDepth)
    throw std::invalid_argument(Where(path) + ": nested deeper than " +
                                std::to_string(adrcert::kMaxScenarioDepth) +
                                " levels (a list that contains itself?)");
  if (h.is_none()) return nullptr;
  if (PyBool_Check(h.ptr())) return h.cast<bool>();
  if (PyLong_Check(h.ptr())) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow == 0) return v;
    const double d = PyLong_AsDouble(h.ptr());
    if (d == -1.0 && PyErr_Occurred()) {
      PyErr_Clear();
      throw std::invalid_argument(Where(path) + " = " +
                                  py::str(h).cast<std::string>().substr(0, 40) +
                                  "...: expected a number within the double range");
    }
    return d;
  }
  if (PyFloat_Check(h.ptr())) {
    const double d = PyFloat_AsDouble(h.ptr());
    if (!std::isfinite(d))
      throw std::invalid_argument(Where(path) + " = " + Num(d) + ": expected a finite number");
    return d;
  }
  if (PyUnicode_Check(h.ptr())) return Utf8(h, Where(path));
  if (PyList_Check(h.ptr()) || PyTuple_Check(h.ptr())) {
    json out = json::array();
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(h);
    for (std::size_t i = 0; i < seq.size(); ++i)
      out.push_back(ToJsonAt(seq[i], Item(path, i), depth + 1));
    return out;
  }
  if (IsMapping(h)) {  // after the list test: a Mapping check imports collections.abc
    json out = json::object();
    for (const auto item : h.attr("items")()) {
      const py::tuple kv = py::reinterpret_borrow<py::tuple>(item);
      if (!PyUnicode_Check(kv[0].ptr()))
        throw std::invalid_argument(Where(path) + ": key " + py::repr(kv[0]).cast<std::string>() +
                                    ": expected a str key");
      const std::string key = Utf8(kv[0], Where(path) + ": key");
      out[key] = ToJsonAt(kv[1], Key(path, key), depth + 1);
    }
    return out;
  }
  // numpy arrays and scalars (and anything else with tolist(), e.g. array.array).
  if (py::hasattr(h, "tolist") && !py::isinstance<py::str>(h)) {
    const py::object plain = h.attr("tolist")();
    if (!plain.is(h)) return ToJsonAt(plain, path, depth);
  }
  throw std::invalid_argument(Where(path) + " = " + py::repr(h).cast<std::string>().substr(0, 60) +
                              ": expected a JSON value (dict, list, number, str, bool or None)");
}

// The keys whose arrays of [lo, hi] pairs stay lists (an open end is null).
constexpr std::string_view kPairListKeys[] = {
    "omega_intervals", "T_intervals",       "T_scale_intervals", "B_scale", "T",
    "friction_slope",  "compensation_slope"};

bool IsPairList(std::string_view key) {
  return std::find(std::begin(kPairListKeys), std::end(kPairListKeys), key) !=
         std::end(kPairListKeys);
}

// An array of equal-length arrays of numbers (or null), at least one number.
bool IsMatrix(const json& j) {
  if (!j.is_array() || j.empty() || !j[0].is_array() || j[0].empty()) return false;
  const std::size_t cols = j[0].size();
  bool any_number = false;
  for (const json& row : j) {
    if (!row.is_array() || row.size() != cols) return false;
    for (const json& x : row) {
      if (x.is_number()) {
        any_number = true;
      } else if (!x.is_null()) {
        return false;
      }
    }
  }
  return any_number;
}

bool IsNumberVector(const json& j) {
  return j.is_array() && std::all_of(j.begin(), j.end(),
                                     [](const json& x) { return x.is_number() || x.is_null(); });
}

double AsDouble(const json& x) {
  return x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

py::object Convert(const json& j, std::string_view key, bool top,
                   std::initializer_list<const char*> vector_keys) {
  switch (j.type()) {
    case json::value_t::null:
      return py::none();
    case json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case json::value_t::number_float:
      return py::float_(j.get<double>());
    case json::value_t::string: {
      // A report's strings are UTF-8 except where they echo bytes of the user's (a file
      // name in another encoding): those become U+FFFD, as in the CLI's printed JSON.
      const std::string& text = j.get_ref<const std::string&>();
      PyObject* str = PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()),
                                           "replace");
      if (str == nullptr) throw py::error_already_set();
      return py::reinterpret_steal<py::str>(str);
    }
    case json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it)
        d[py::str(it.key())] = Convert(it.value(), it.key(), false, vector_keys);
      return d;
    }
    case json::value_t::array: {
      if (!IsPairList(key) && IsMatrix(j)) {
        const auto rows = static_cast<py::ssize_t>(j.size());
        const auto cols = static_cast<py::ssize_t>(j[0].size());
        py::array_t<double> a({rows, cols});
        auto m = a.mutable_unchecked<2>();
        for (py::ssize_t r = 0; r < rows; ++r)
          for (py::ssize_t c = 0; c < cols; ++c)
            m(r, c) = AsDouble(j[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]);
        return a;
      }
      const bool vector = top && IsNumberVector(j) &&
                          std::any_of(vector_keys.begin(), vector_keys.end(),
                                      [&](const char* k) { return key == k; });
      if (vector) {
        py::array_t<double> a(static_cast<py::ssize_t>(j.size()));
        auto v = a.mutable_unchecked<1>();
        for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<py::ssize_t>(i)) = AsDouble(j[i]);
        return a;
      }
      py::list l;
      for (const json& x : j) l.append(Convert(x, key, false, vector_keys));
      return l;
    }
    default:
      return py::none();
  }
}

}  // namespace

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

bool IsMapping(py::handle value) {
  return PyDict_Check(value.ptr()) ||
         py::isinstance(value, py::module_::import("collections.abc").attr("Mapping"));
}

json ToJson(py::handle value, const std::string& path) { return ToJsonAt(value, path, 0); }

py::object ToPython(const json& j, std::initializer_list<const char*> vector_keys) {
  if (!j.is_object()) return Convert(j, "", false, vector_keys);
  py::dict d;
  for (auto it = j.begin(); it != j.end(); ++it)
    d[py::str(it.key())] = Convert(it.value(), it.key(), true, vector_keys);
  return d;
}

}  // namespace adrcert_python
