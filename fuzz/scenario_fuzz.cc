// libFuzzer target: a scenario file's text through YAML::Load (whose
// exceptions LoadScenario reports as "not valid YAML") into
// scenario::ParseScenario. Bad input must throw InputError; anything else
// escaping is a finding (libFuzzer reports it as a deadly signal). A scenario
// that parses must come back from ScenarioYaml as YAML that parses to the
// same scenario (the resolved file `crane batch` writes per case).
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <string>

#include "scenario/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crane::scenario;
  const std::string text(reinterpret_cast<const char*>(data), size);
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return 0;
  }
  std::string resolved;
  try {
    resolved = ScenarioYaml(ParseScenario(node, "fuzz.yaml", "/fuzz"));
  } catch (const crane::InputError&) {
    return 0;
  }
  // The resolved file reads back (no InputError) to the same scenario.
  const Scenario again = ParseScenario(YAML::Load(resolved), "resolved.yaml", "/fuzz");
  if (ScenarioYaml(again) != resolved) __builtin_trap();
  return 0;
}
