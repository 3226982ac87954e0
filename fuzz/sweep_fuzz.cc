// libFuzzer target: a sweep file's text into studies::ParseSweep, as if the file
// were in the repository's sweeps/ folder (so `base: ../scenarios/...` finds
// the shipped scenarios). Bad input must throw InputError; anything else
// escaping is a finding. Every case of a sweep that parses has its id and
// one value per varied key. At most 1000 cases (the file format's limit is
// 100000; expanding a case costs about 1 ms under the sanitizers, and inputs
// of 40000 cases had slowed the long run to 450 inputs/s).
#include <cstddef>
#include <cstdint>
#include <string>

#include "studies/batch.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crane::studies;
    const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const Sweep s = ParseSweep(text, CRANE_FUZZ_SWEEP_DIR "/fuzz.yaml", 1000);
    if (s.cases.empty()) __builtin_trap();
    for (const auto& c : s.cases)
      if (c.varied.size() != s.varied_keys.size() || c.id.empty() || c.scenario.run.name != c.id) __builtin_trap();
  } catch (const crane::InputError&) {
  }
  return 0;
}
