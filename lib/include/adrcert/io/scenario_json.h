#pragma once
/// @file scenario_json.h
/// Reading a Scenario from the JSON format of docs/json.md.

#include <cstddef>
#include <string>

#include "adrcert/model/scenario.h"

namespace adrcert {

/// Largest scenario accepted (1 MiB; the shipped ones are below 2 KiB).
inline constexpr std::size_t kMaxScenarioBytes = std::size_t{1} << 20;
/// Longest wait for data from a scenario that is a stream (a FIFO, a pipe, a device) [s].
inline constexpr double kScenarioIdleSeconds = 10.0;
/// Deepest JSON nesting accepted (the format needs 4 levels).
inline constexpr int kMaxScenarioDepth = 64;

/// Parses a scenario from JSON text. `source` names it in messages.
/// @throws std::invalid_argument with one message naming the field, its value and what
///         was expected: malformed JSON (with line and column), text over kMaxScenarioBytes
///         or nested deeper than kMaxScenarioDepth (refused before parsing), duplicate keys,
///         numbers beyond the double range (naming the field), unknown keys, wrong types or
///         sizes, and every model check of ValidatePlant, ValidateGains, ValidateWeights.
Scenario ParseScenario(const std::string& json_text, const std::string& source = "<string>");

/// Reads and parses a file (a regular file, or a stream — FIFO, pipe, device — read as data
/// arrives). @throws std::invalid_argument also when it cannot be read, when it is larger
/// than kMaxScenarioBytes, or when a stream delivers no data for kScenarioIdleSeconds.
Scenario LoadScenarioFile(const std::string& path);

}  // namespace adrcert
