// The keys of a scenario's `model_overrides`, each with its range and its
// target, in one table: the scenario reader (scenario.cc) and the writer
// (ScenarioYaml) both walk it, so a key's name, range and target are written
// once. Two kinds of target: a plugin attribute on named instances, compiled
// into the plant (sim::ModelSource), or a field of the compiled model set on
// the run's own copy (sim::ApplyModelOverrides: no compile, one model shared).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "scenario/run_spec.h"

namespace crane::scenario {

struct OverrideKey {
  const char* key;  // under model_overrides
  double lo, hi;    // the accepted range
  bool lo_open;
  const char* unit;
  // A plugin attribute on these instances; with per_cylinder, 3 numbers
  // [main, knuckle, telescope], instance i gets number i, else one for all.
  std::vector<const char*> instances;
  const char* attribute = nullptr;
  bool per_cylinder = false;
  // Or a field of the compiled model (ModelOverrides), when attribute is null.
  std::optional<double> ModelOverrides::*field = nullptr;
};

// In the order ScenarioYaml writes them.
const std::vector<OverrideKey>& OverrideKeys();
// The key's values into the run (1 number, or 3 with per_cylinder), and back
// (nullopt when the run does not override it).
void SetOverride(RunSpec& run, const OverrideKey& key, const std::vector<double>& values);
std::optional<std::vector<double>> GetOverride(const RunSpec& run, const OverrideKey& key);
// The same by name, checked as a scenario file's value is (a command line's
// override, crane experiment --flex-scale): throws InputError naming
// model_overrides.KEY for an unknown key, a wrong count or a value out of range.
void ApplyOverride(RunSpec& run, const std::string& key, const std::vector<double>& values);

}  // namespace crane::scenario
