#include "scenario/override_keys.h"

#include <fmt/format.h>

#include "core/errors.h"

namespace crane::scenario {

const std::vector<OverrideKey>& OverrideKeys() {
  static const std::vector<OverrideKey> keys{
      {"flex_stiffness", 0.0, 1e9, true, "N m/rad", {}, nullptr, false, &ModelOverrides::flex_stiffness},
      {"flex_damping", 0.0, 1e8, false, "N m s/rad", {}, nullptr, false, &ModelOverrides::flex_damping},
      // Coulomb friction of each stage (the joints' frictionloss).
      {"telescope_friction", 0.0, 1e6, false, "N", {}, nullptr, false, &ModelOverrides::telescope_friction},
      {"bulk_modulus", 1e7, 5e9, false, "Pa", {"main", "knuckle", "telescope"}, "bulk_liquid"},
      {"valve_flow", 1e-6, 1.0, false, "m^3/s", {"main", "knuckle", "telescope"}, "rated_flow", true},
      // The plant's deadbands over the MJCF's (Table 6); the controller keeps inverting Table 6's.
      {"deadband_scale", 0.0, 2.5, false, "", {"main", "knuckle", "telescope"}, "deadband_scale"},
      // The main and knuckle cylinders' Coulomb friction (the stages' is telescope_friction).
      {"cylinder_friction", 0.0, 1e5, false, "N", {"main", "knuckle"}, "coulomb"},
  };
  return keys;
}

void SetOverride(RunSpec& run, const OverrideKey& k, const std::vector<double>& v) {
  if (!k.attribute) {
    run.overrides.*k.field = v.at(0);
    return;
  }
  for (size_t i = 0; i < k.instances.size(); ++i) {
    run.plugin_overrides[k.instances[i]][k.attribute] = k.per_cylinder ? v.at(i) : v.at(0);
  }
}

std::optional<std::vector<double>> GetOverride(const RunSpec& run, const OverrideKey& k) {
  if (!k.attribute) {
    const auto& v = run.overrides.*k.field;
    if (!v) return std::nullopt;
    return std::vector<double>{*v};
  }
  std::vector<double> out;
  for (size_t i = 0; i < (k.per_cylinder ? k.instances.size() : 1); ++i) {
    const auto inst = run.plugin_overrides.find(k.instances[i]);
    if (inst == run.plugin_overrides.end()) return std::nullopt;
    const auto a = inst->second.find(k.attribute);
    if (a == inst->second.end()) return std::nullopt;
    out.push_back(a->second);
  }
  return out;
}

void ApplyOverride(RunSpec& run, const std::string& name, const std::vector<double>& values) {
  std::string known;
  for (const auto& k : OverrideKeys()) {
    known += (known.empty() ? "" : ", ") + std::string(k.key);
    if (name != k.key) continue;
    const size_t n = k.per_cylinder ? 3 : 1;
    if (values.size() != n) throw InputError(fmt::format("model_overrides.{}: expected {} number(s), found {}", name, n, values.size()));
    for (double v : values) {
      if (!(v >= k.lo && v <= k.hi) || (k.lo_open && v == k.lo)) {
        throw InputError(fmt::format("model_overrides.{}: {} is outside {}{}, {}] {}", name, v, k.lo_open ? "(" : "[", k.lo, k.hi, k.unit));
      }
    }
    SetOverride(run, k, values);
    return;
  }
  throw InputError(fmt::format("model_overrides.{}: unknown key (known here: {})", name, known));
}

}  // namespace crane::scenario
