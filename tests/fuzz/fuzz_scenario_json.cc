// Fuzz target: a teleoperation scenario file (host/fixture/scenario.h) from any text. The
// parser refuses bad text with apprentice::Error and nothing else; a scenario it accepts is
// valid and round-trips through scenarioToJson.
#include <string>

#include "common/error.h"
#include "host/fixture/scenario.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace apprentice::fixture;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scenario s;
  try {
    s = parseScenarioJson(text, "fuzz");
  } catch (const apprentice::Error&) {
    return 0;
  }
  validateScenario(s, "fuzz");  // throws (and the fuzzer reports it) if the parser let it through
  const Scenario again = parseScenarioJson(scenarioToJson(s), "fuzz");
  FUZZ_CHECK(again.waypoints_m.size() == s.waypoints_m.size() && again.detour_m.size() == s.detour_m.size());
  for (size_t i = 0; i < s.waypoints_m.size(); ++i) FUZZ_CHECK((again.waypoints_m[i] - s.waypoints_m[i]).norm() < 1e-9);
  return 0;
}
