// Sweep files (docs/scenario.md, "Sweeps"): a base scenario, the keys every
// case fixes (`set:`), the keys to vary (lists, ranges, `product`, `zip`,
// `random` draws). The base is read once into a typed document; a case is a
// list of (key, typed value) assignments over it, each checked by the key
// table (scenario/keys.h) and blamed, when bad, on the sweep's own line. Every
// case is expanded and resolved before anything runs. The acceptance (`spec:`)
// is the caller's (studies/spec.h): this reader only allows the key.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "scenario/scenario.h"

namespace crane::scenario {

struct SweepCase {
  std::string id;  // "case-0007"
  // Key path -> value: a listed value as the sweep writes it, a range's or a draw's in the
  // shortest form that reads back to the value the case runs.
  std::vector<std::pair<std::string, std::string>> varied;
  Scenario scenario;
};

struct Sweep {
  std::string name, file;
  std::vector<std::string> varied_keys;  // the product's, the zip's, then the random block's
  std::vector<SweepCase> cases;
  std::optional<uint64_t> seed;                                  // the random block's, if it has one
  std::vector<std::pair<std::string, std::string>> random_keys;  // key -> "uniform [a, b]", in order
};

// What a command line changes in a sweep's random block (crane batch --only, --count).
struct SweepOptions {
  std::string only;  // draw this random key alone; every other keeps the base's value
  size_t count = 0;  // the first `count` draws instead of the block's count (0: the block's)
};

// Reads, expands and validates every case; throws InputError naming the file, line and key.
Sweep LoadSweepCases(const std::string& path, const SweepOptions& options = {});
// The same from the sweep file's text; `path` names the file in messages and
// its folder is where the base scenario is looked up. `max_cases` is the
// limit (fuzz/sweep_fuzz.cc lowers it: under the sanitizers a case costs
// about 1 ms to expand, so a 40-byte range of 100000 cases stalls the fuzzer).
Sweep ParseSweepCases(const std::string& text, const std::string& path, size_t max_cases = 100000,
                      const SweepOptions& options = {});

}  // namespace crane::scenario
