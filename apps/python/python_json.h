#pragma once
// Python objects <-> JSON for the module: scenarios come in as dicts (or any mapping, with
// numpy arrays and scalars anywhere a JSON array or number goes) and are read by the same
// scenario reader as files (io/scenario_json.h); reports go out as dicts with the CLI's
// --json keys, matrices and grids as numpy arrays.

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <string>

namespace adrcert_python {

namespace py = pybind11;
using json = nlohmann::json;

/// A number as the messages print it (10 significant digits, as the CLI's).
std::string Num(double x);

/// A dict or any collections.abc.Mapping.
bool IsMapping(py::handle value);

/// A Python value as JSON. Dicts (mappings with str keys), lists, tuples, numpy arrays and
/// scalars, numbers, strings, bools and None. `path` names the value in messages
/// ("plant.T[0]").
/// @throws std::invalid_argument naming the path for a non-finite float, a non-str key, an
///         int beyond the double range, a value of another type, or nesting deeper than
///         adrcert::kMaxScenarioDepth (which also stops self-containing lists).
json ToJson(py::handle value, const std::string& path);

/// A report as a Python dict: every matrix (an array of two or more equal-length rows of
/// numbers, or one such row; null entries become NaN) a 2-D float64 numpy array, except the
/// [lo, hi] pair lists (ω and T intervals, the robust box's ranges), which stay lists of
/// lists. Top-level keys in `vector_keys` that hold arrays of numbers become 1-D arrays.
py::object ToPython(const json& j, std::initializer_list<const char*> vector_keys = {});

}  // namespace adrcert_python
