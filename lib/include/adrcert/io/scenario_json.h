#pragma once
/// @file scenario_json.h
/// Reading a Scenario from the JSON format of INTERFACES.md.

#include <string>

#include "adrcert/model/scenario.h"

namespace adrcert {

/// Parses a scenario from JSON text. `source` names it in messages.
/// @throws std::invalid_argument with one message naming the field, its value and what
///         was expected: malformed JSON (with line and column), unknown keys, wrong types
///         or sizes, and every model check of ValidatePlant, ValidateGains, ValidateWeights.
Scenario ParseScenario(const std::string& json_text, const std::string& source = "<string>");

/// Reads and parses a file. @throws std::invalid_argument also when it cannot be read.
Scenario LoadScenarioFile(const std::string& path);

}  // namespace adrcert
