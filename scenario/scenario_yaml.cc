// ScenarioYaml: the fully resolved scenario written back as YAML, every key of
// the table (scenario/keys.h) that has a value, each number in its shortest
// form that reads back to the same double; LoadScenario reads it back to the
// same run.
#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "scenario/keys.h"

namespace crane::scenario {

namespace {

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts;
  for (size_t from = 0;;) {
    const size_t dot = path.find('.', from);
    parts.push_back(path.substr(from, dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

void Emit(YAML::Emitter& e, const Value& v) {
  auto number = [](double d) { return Text(Value(d)); };
  if (const auto* t = std::get_if<Triple>(&v)) {
    e << YAML::Flow << YAML::BeginSeq << number((*t)[0]) << number((*t)[1]) << number((*t)[2]) << YAML::EndSeq;
  } else if (const auto* list = std::get_if<std::vector<Impulse>>(&v)) {
    e << YAML::BeginSeq;
    for (const auto& i : *list) {
      e << YAML::Flow << YAML::BeginMap << YAML::Key << "time" << YAML::Value << number(i.time) << YAML::Key
        << "duration" << YAML::Value << number(i.duration) << YAML::Key << "force" << YAML::Value << number(i.force)
        << YAML::EndMap;
    }
    e << YAML::EndSeq;
  } else if (const auto* b = std::get_if<bool>(&v)) {
    e << *b;
  } else {
    e << Text(v);
  }
}

}  // namespace

std::string ScenarioYaml(const Scenario& s) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  std::vector<std::string> open;  // the sections the emitter is in
  for (const auto& k : Keys()) {  // the reader's table, in its order
    const auto v = k.get(s);
    if (!v) continue;
    auto parts = Split(k.path);
    const std::string leaf = parts.back();
    parts.pop_back();
    size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) ++common;
    for (; open.size() > common; open.pop_back()) e << YAML::EndMap;
    for (; open.size() < parts.size(); open.push_back(parts[open.size()])) {
      e << YAML::Key << parts[open.size()] << YAML::Value << YAML::BeginMap;
    }
    e << YAML::Key << leaf << YAML::Value;
    Emit(e, *v);
  }
  for (; !open.empty(); open.pop_back()) e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace crane::scenario
