// The random block of a sweep file (docs/scenario.md, "Sweeps"): its keys, their distributions and
// the counter-based draws; internal to scenario/sweep.cc.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "scenario/sweep.h"

namespace crane::scenario::sweep_detail {

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& what);
// A node as the file writes it, in flow style (a list's value as it is shown in the tables).
std::string NodeText(const YAML::Node& v);

struct RandomKey {
  std::string key, kind;  // kind: uniform, normal or integer
  double a = 0, b = 0;    // [a, b], or mean and standard deviation
};

// Draw r of a random key: the value the case runs, as it is drawn (no rounding).
double Draw(const RandomKey& k, uint64_t seed, uint64_t r);

// The random block: {count: N, seed: S, keys_from: FILE, keys: {KEY: {uniform: [a, b]} |
// {normal: [mean, sd]} | {integer: [a, b]}}}. keys_from names a file of such keys (a set shared
// by several sweeps, relative to the sweep's folder); keys adds to it.
struct RandomBlock {
  size_t count = 1;
  uint64_t seed = 0;
  std::vector<RandomKey> keys;
  std::vector<YAML::Node> marks;
  std::vector<std::string> files;  // where each key was written, for messages
};
RandomBlock ParseRandom(const std::string& file, const YAML::Node& n, size_t max_cases);
// --only KEY, --count N (crane batch) applied to the block.
void ApplyOptions(const std::string& path, const SweepOptions& o, RandomBlock& b);

}  // namespace crane::scenario::sweep_detail
