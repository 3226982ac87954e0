// A scenario file read but not yet resolved: the typed value of each key it
// gives, with where it was written. A sweep case is the base's document with
// its own assignments over it (scenario/sweep.h), and a command line's option
// one more; Resolve then applies them through the key table (scenario/keys.h)
// onto the defaults and derives what the file leaves out. No value becomes
// text on the way.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "scenario/keys.h"

namespace YAML {
class Node;
}

namespace crane::scenario {

struct Assignment {
  std::string key;  // a key of the table
  Value value;      // checked against it
  Where where;
};

struct Document {
  std::vector<Assignment> values;         // one per key
  std::map<std::string, Where> sections;  // each mapping read ("" the top level), for a missing key's message
  const Assignment* Find(const std::string& key) const;
  // Replaces the key's assignment, or adds it.
  void Set(Assignment a);
};

// Reads every key of a scenario file's node, strictly: an unknown key, a wrong
// type or a value outside its range throws ValueError naming the file, the
// line and the key.
Document ReadDocument(const YAML::Node& node, const std::string& file);
// The value `node` gives `key` (a key of the table, or a section: then each of
// the keys it names), checked; every assignment and error placed at `where`.
// What a sweep's `set:` and its values are.
std::vector<Assignment> ReadAt(const std::string& key, const YAML::Node& node, const Where& where);
// One typed value for `key`, checked (a sweep's draw): throws ValueError at `where`.
Assignment Assign(const std::string& key, Value value, const Where& where);

// The scenario: the defaults (run_spec.h, scenario.h), the assignments in the
// table's order, then what is derived (path.to, path.duration, duration) and
// the model and weights paths relative to `base_dir`. Throws ValueError at the
// assignment (or the section) at fault.
Scenario Resolve(const Document& doc, const std::string& base_dir);

}  // namespace crane::scenario
