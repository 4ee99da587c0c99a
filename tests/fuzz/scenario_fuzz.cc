// libFuzzer target over the scenario reader and what follows it for a scenario that
// parses: the library's own validation, the models, the derived bound inputs, the robust box and
// the exact stability verdict (cheap for the small n a fuzzer reaches). The contract under test:
// any byte string either gives a Scenario or std::invalid_argument — never a crash, another
// exception, a hang, unbounded memory or undefined behaviour (built with ASan and UBSan).
// Run: bash scripts/fuzz.sh [seconds] (docs/building.md "Sanitizers and fuzzing").

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "adrcert/analysis/exact_stability.h"
#include "adrcert/analysis/numerical_warnings.h"
#include "adrcert/analysis/robust_loop.h"
#include "adrcert/io/scenario_json.h"
#include "adrcert/workflows/scenario_models.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  adrcert::Scenario s;
  try {
    s = adrcert::ParseScenario(text, "fuzz.json");
  } catch (const std::invalid_argument&) {
    return 0;  // refused with a message: the expected outcome for most inputs
  }
  // A scenario the reader accepts passes the library's own checks (no second opinion).
  adrcert::ValidateScenario(s);
  (void)adrcert::MakeLoopModel(s);
  (void)adrcert::DeriveBoundInputs(s);
  (void)adrcert::NumericalWarnings(s.plant, s.gains);
  // The robust box (docs/theory.md §11) is well formed for every accepted scenario.
  adrcert::ValidateRobustBox(adrcert::RobustBoxOf(s));
  if (s.n() <= 2) (void)adrcert::AnalyzeExactStability(s.plant, s.physical(), s.compensation.w_c);
  return 0;
}
