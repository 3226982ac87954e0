// Every key of a scenario file in one table: its kind, its range and unit, and
// its target in the Scenario. The reader (scenario/document.h), the writer
// (ScenarioYaml), a sweep's assignments (scenario/sweep.h) and a command
// line's override (ApplyOverride) all go through it, so a key's name, range
// and target are written once, and a value stays a typed value from the file
// to the run (docs/scenario.md).
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/errors.h"
#include "scenario/scenario.h"

namespace crane::scenario {

using Triple = std::array<double, 3>;  // [main, knuckle, telescope]
// A key's typed value: read from a file, drawn by a sweep or set by a program.
using Value = std::variant<double, bool, std::string, Triple, std::vector<Impulse>>;

enum class Kind { kNumber, kWhole, kBool, kText, kTriple, kImpulses };

// Where a value was written: the file, its 1-based line and, for a sweep's
// value, the name the sweep gives it ("set.payload"; empty for a scenario
// file's own value).
struct Where {
  std::string file;
  int line = 1;
  std::string label;
};

// A value that breaks its key's rule, without the place: the key at fault (an
// element as KEY[i]) and the reason. Check throws it; the reader adds the place.
struct KeyFault {
  std::string key, reason;
  int element = -1;  // a list's element at fault (KEY[i]), else -1
};

// A value's fault with its place: "FILE:LINE: KEY: REASON" (InputError, exit 2).
class ValueError : public InputError {
 public:
  ValueError(Where where, const std::string& key, std::string reason)
      : InputError(InputError::At(where.file, where.line, key, reason)),
        where_(std::move(where)),
        reason_(std::move(reason)) {}
  const Where& where() const { return where_; }
  const std::string& reason() const { return reason_; }

 private:
  Where where_;
  std::string reason_;
};

struct Key {
  std::string path;  // "controller.kp"
  Kind kind = Kind::kNumber;
  double lo = 0, hi = 0;  // the accepted range of a number (of each of a triple's)
  bool lo_open = false;
  std::string unit;
  std::function<void(Scenario&, const Value&)> set;
  // The value to write back; empty when there is none of its own (an override not set, a
  // preset, which ScenarioYaml writes as the keys it sets).
  std::function<std::optional<Value>(const Scenario&)> get;
  // A check beyond kind and range (a stroke, a word): throws KeyFault.
  std::function<void(const Value&)> check;
};

// The table, in the order values are applied (a preset before the keys it
// starts from) and written.
const std::vector<Key>& Keys();
// The key named `path`, or null.
const Key* FindKey(const std::string& path);
// The names one level below `section` ("" the top level; "controller"), sorted.
std::vector<std::string> KeysIn(const std::string& section);
// True when `path` names a section: keys lie below it.
bool IsSection(const std::string& path);

// Throws KeyFault when `v` is not of the key's kind, outside its range or fails its check.
void Check(const Key& key, const Value& v);
// A value as it is written back: numbers in their shortest form that reads back to the
// same double ("0.395"), a triple as [a, b, c].
std::string Text(const Value& v);

// A command line's model override (crane experiment --flex-scale) by its name under
// model_overrides, checked as a file's value is: throws InputError naming
// model_overrides.KEY for an unknown key, a wrong count or a value out of range.
void ApplyOverride(RunSpec& run, const std::string& key, const std::vector<double>& values);

}  // namespace crane::scenario
