// One strict reader for every plugin's MJCF attributes: a value is a number
// only if all of it is (no "4.0abc"), inside its physical range, and present
// if required. Errors name the plugin instance, the attribute and the value.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/errors.h"
#include "core/number.h"

namespace crane::plugins {

// A closed or open interval a value must lie in, with its unit for messages.
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  const char* unit = "";
};
inline Range Positive(const char* unit, double hi = 1e300) { return {0.0, hi, true, false, unit}; }
inline Range NonNegative(const char* unit, double hi = 1e300) { return {0.0, hi, false, false, unit}; }

// A run's override of a plugin attribute is a custom numeric of this name
// ("override:main:bulk_liquid"), added by sim::ModelSource through mjSpec. Not
// the config attribute itself: MuJoCo's plugin configuration is a text map
// reachable only as a std::map of MuJoCo's own C++ library (mjs_setPluginAttributes
// takes it as void*; the shipped libmujoco is built against libc++, we against
// libstdc++), so an override would have to be text, through an ABI we do not
// share. A numeric is a double from mjs_setDouble to m->numeric_data: no number
// becomes text between the scenario and the plugin. It wins over the attribute.
std::string OverrideNumericName(const std::string& instance, const std::string& attribute);

class Attributes {
 public:
  // `plugin` is the plugin's registered name, for messages.
  Attributes(const mjModel* m, int instance, std::string plugin);

  // A number: the run's override if it has one (OverrideNumericName), else the
  // attribute; if absent, `fallback` when given, else InputError "missing".
  double Number(const char* key, const Range& range, std::optional<double> fallback = std::nullopt) const;
  // N space-separated numbers.
  template <size_t N>
  std::array<double, N> Numbers(const char* key, const Range& range,
                                std::optional<std::array<double, N>> fallback = std::nullopt) const {
    const auto v = List(key, N, range, fallback ? std::optional(std::vector<double>(fallback->begin(), fallback->end()))
                                                : std::nullopt);
    std::array<double, N> out{};
    for (size_t i = 0; i < N; ++i) out[i] = v[i];
    return out;
  }
  int Integer(const char* key, int lo, int hi, std::optional<int> fallback = std::nullopt) const;
  std::string Choice(const char* key, const std::vector<std::string>& options) const;
  // A required name: letters, digits and '_' only.
  std::string Name(const char* key) const;

  // "plugin 'crane.cylinder' instance 'main'": the prefix of every message.
  const std::string& where() const { return where_; }
  [[noreturn]] void Fail(const std::string& message) const;

 private:
  std::optional<std::string_view> Raw(const char* key) const;
  // The override numeric's value, if the model has one for key.
  std::optional<double> Override(const char* key) const;
  std::vector<double> List(const char* key, size_t n, const Range& range,
                           std::optional<std::vector<double>> fallback) const;

  const mjModel* m_;
  int instance_;
  std::string name_, where_;
};

// The project's strict number reader (core/number.h).
using crane::ParseNumber;

// What Attributes does with one attribute's text, without a model (tests and
// the fuzz target fuzz/attributes_fuzz.cc call these directly). `raw` is the
// attribute's value, nullopt when absent or blank (AttributeText); errors are
// InputError "<where>: <message>", exactly the messages of Attributes.
namespace attribute {
std::optional<std::string_view> AttributeText(const char* value);  // nullptr or blank: nullopt
double Number(const std::string& where, const char* key, std::optional<std::string_view> raw, const Range& range,
              std::optional<double> fallback);
// An overridden value, checked against the same range.
double Checked(const std::string& where, const char* key, double value, const Range& range);
std::vector<double> List(const std::string& where, const char* key, std::optional<std::string_view> raw, size_t n,
                         const Range& range, std::optional<std::vector<double>> fallback);
int Integer(const std::string& where, const char* key, std::optional<std::string_view> raw, int lo, int hi,
            std::optional<int> fallback);
std::string Choice(const std::string& where, const char* key, std::optional<std::string_view> raw,
                   const std::vector<std::string>& options);
std::string Name(const std::string& where, const char* key, std::optional<std::string_view> raw);
}  // namespace attribute

}  // namespace crane::plugins
