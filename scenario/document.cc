#include "scenario/document.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/number.h"

namespace crane::scenario {

const Assignment* Document::Find(const std::string& key) const {
  for (const auto& a : values) {
    if (a.key == key) return &a;
  }
  return nullptr;
}

void Document::Set(Assignment a) {
  for (auto& old : values) {
    if (old.key == a.key) {
      old = std::move(a);
      return;
    }
  }
  values.push_back(std::move(a));
}

namespace {

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Why `key` is not a key of the table: a part of it is a value, or its section has no such key.
std::string NotAKey(const std::string& key) {
  std::string section;
  for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
    const std::string prefix = key.substr(0, dot);
    if (FindKey(prefix) && !IsSection(prefix)) return "a part of this key path is not a mapping in the scenario";
    if (IsSection(prefix)) section = prefix;
  }
  return fmt::format("unknown key (known here: {})", Joined(KeysIn(section)));
}

// A mapping's checks and the conversion of each value by its key's kind. With `fixed`, every
// value and error is placed there (a sweep's value); else at its node's line in `file`.
class Reader {
 public:
  Reader(std::string file, const Where* fixed, Document& doc) : file_(std::move(file)), fixed_(fixed), doc_(doc) {}

  Where At(const YAML::Node& n) const { return fixed_ ? *fixed_ : Where{file_, LineOf(n), ""}; }
  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& reason) const {
    throw ValueError(At(at), key, reason);
  }

  // A key's node: a section's mapping, or a value.
  void Node(const std::string& path, const YAML::Node& v) {
    const Key* k = FindKey(path);
    if (IsSection(path) && (v.IsMap() || !k)) {
      Section(path, v);
    } else if (k) {
      Leaf(*k, v);
    } else {
      Fail(v, path, NotAKey(path));
    }
  }

  void Section(const std::string& path, const YAML::Node& n) {
    const std::string name = path.empty() ? "(top level)" : path;
    if (!n.IsMap()) Fail(n, name, "expected a mapping of keys");
    doc_.sections.emplace(path, At(n));
    const auto known = KeysIn(path);
    std::set<std::string> seen;
    for (const auto& kv : n) {
      if (!kv.first.IsScalar()) Fail(kv.first, name, "a key must be a plain word");
      const std::string key = kv.first.Scalar(), full = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) Fail(kv.first, full, "given twice");
      if (kv.second.IsNull()) Fail(kv.first, full, "has no value");
      if (std::find(known.begin(), known.end(), key) == known.end()) {
        Fail(kv.first, full, fmt::format("unknown key (known here: {})", Joined(known)));
      }
      Node(full, kv.second);
    }
  }

 private:
  double NumberAt(const YAML::Node& v, const std::string& key) const {
    const auto d = v.IsScalar() ? ParseNumber(v.Scalar()) : std::nullopt;  // core/number.h
    if (!d)
      Fail(v, key,
           fmt::format("expected a number, found '{}'", v.IsScalar() ? v.Scalar() : std::string("a list or map")));
    return *d;
  }

  Value Convert(const Key& k, const YAML::Node& v) const {
    switch (k.kind) {
      case Kind::kNumber:
      case Kind::kWhole:
        return NumberAt(v, k.path);
      case Kind::kBool: {
        bool b = false;
        if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b)) {
          Fail(v, k.path,
               fmt::format("expected true or false, found '{}'", v.IsScalar() ? v.Scalar() : "a list or map"));
        }
        return b;
      }
      case Kind::kText:
        if (!v.IsScalar()) Fail(v, k.path, "expected a string");
        return v.Scalar();
      case Kind::kTriple: {
        if (!v.IsSequence() || v.size() != 3)
          Fail(v, k.path, "expected a list of 3 numbers [main, knuckle, telescope]");
        Triple t{};
        for (int i = 0; i < 3; ++i) t[i] = NumberAt(v[i], fmt::format("{}[{}]", k.path, i));
        return t;
      }
      case Kind::kImpulses:
        return Impulses(v);
    }
    return {};
  }

  std::vector<Impulse> Impulses(const YAML::Node& list) const {
    if (!list.IsSequence()) Fail(list, "impulses", "expected a list of {time, duration, force}");
    std::vector<Impulse> out;
    for (size_t i = 0; i < list.size(); ++i) {
      const YAML::Node e = list[i];
      const std::string at = fmt::format("impulses[{}]", i);
      if (!e.IsMap()) Fail(e, at, "expected a mapping of keys");
      std::set<std::string> seen;
      for (const auto& kv : e) {
        if (!kv.first.IsScalar()) Fail(kv.first, at, "a key must be a plain word");
        const std::string key = kv.first.Scalar();
        if (!seen.insert(key).second) Fail(kv.first, at + "." + key, "given twice");
        if (kv.second.IsNull()) Fail(kv.first, at + "." + key, "has no value");
        if (key != "time" && key != "duration" && key != "force") {
          Fail(kv.first, at + "." + key, "unknown key (known here: duration, force, time)");
        }
      }
      for (const char* required : {"time", "force"}) {
        if (!e[required]) Fail(e, at + "." + required, "missing (required)");
      }
      Impulse p;
      p.time = NumberAt(e["time"], at + ".time");
      if (e["duration"]) p.duration = NumberAt(e["duration"], at + ".duration");
      p.force = NumberAt(e["force"], at + ".force");
      out.push_back(p);
    }
    return out;
  }

  void Leaf(const Key& k, const YAML::Node& v) {
    const Value value = Convert(k, v);
    try {
      Check(k, value);
    } catch (const KeyFault& f) {  // an element's fault at the element's line
      const YAML::Node at = f.element >= 0 && v.IsSequence() ? v[f.element] : v;
      Fail(at, f.key, f.reason);
    }
    doc_.Set({k.path, value, At(v)});
  }

  std::string file_;
  const Where* fixed_;
  Document& doc_;
};

std::string ResolvePath(const std::string& p, const std::string& base_dir) {
  if (p.empty() || p == "default") return "";
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

}  // namespace

Document ReadDocument(const YAML::Node& node, const std::string& file) {
  Document doc;
  Reader(file, nullptr, doc).Section("", node);
  return doc;
}

std::vector<Assignment> ReadAt(const std::string& key, const YAML::Node& node, const Where& where) {
  Document doc;
  Reader reader(where.file, &where, doc);
  if (!FindKey(key) && !IsSection(key)) reader.Fail(node, key, NotAKey(key));
  reader.Node(key, node);
  return doc.values;
}

Assignment Assign(const std::string& key, Value value, const Where& where) {
  const Key* k = FindKey(key);
  if (!k) throw ValueError(where, key, IsSection(key) ? "expected a mapping of keys" : NotAKey(key));
  try {
    Check(*k, value);
  } catch (const KeyFault& f) {
    throw ValueError(where, f.key, f.reason);
  }
  return {key, std::move(value), where};
}

Scenario Resolve(const Document& doc, const std::string& base_dir) {
  Scenario sc;  // the one set of defaults (run_spec.h, scenario.h)
  for (const auto& k : Keys()) {
    if (const Assignment* a = doc.Find(k.path)) k.set(sc, a->value);
  }
  auto section = [&](const std::string& s) {
    const auto it = doc.sections.find(s);
    return it != doc.sections.end() ? it->second : doc.sections.count("") ? doc.sections.at("") : Where{};
  };
  RunSpec& r = sc.run;
  if (!doc.Find("name")) throw ValueError(section(""), "name", "missing (required)");
  if (!doc.sections.count("path") && !doc.Find("path.from"))
    throw ValueError(section(""), "path", "missing (required)");
  if (!doc.Find("path.from")) throw ValueError(section("path"), "path.from", "missing (required)");
  if (!doc.Find("path.to")) r.to = r.from;
  if (!doc.Find("path.duration")) {  // derived: checked here, naming the key it came from
    r.path_duration = PathDuration(r.from, r.to, r.speed_fraction);
    if (!(r.path_duration <= kMaxDuration)) {
      const Assignment* f = doc.Find("path.speed_fraction");
      throw ValueError(f ? f->where : section("path"), "path.speed_fraction",
                       fmt::format("{} gives a path duration of {:g} s, more than {} s", r.speed_fraction,
                                   r.path_duration, kMaxDuration));
    }
  }
  if (!doc.Find("duration")) {
    r.duration = r.path_start + r.path_duration + 20.0;
    if (!(r.duration <= kMaxDuration)) {
      throw ValueError(section(""), "duration",
                       fmt::format("not given, and path.start + path.duration + 20 s is {:g} s, more than {} s",
                                   r.duration, kMaxDuration));
    }
  }
  // The stiffness adaptation rings the crane in its window and fades the static compensation in
  // after it (controller/compensator/stiffness_adaptation.h): a path that starts sooner moves the
  // crane while it is being identified, and the scale it fixes is wrong (on the lab path from
  // 0.5 s: 1.11 on the calibrated crane, 88.7% where 99.2% without it). Refused, not run.
  const auto& ctl = r.controller;
  if (ctl.AdaptsStiffness() && r.path_start < ctl.stiffness.window_s + ctl.static_fade_in_s - 1e-9) {
    const Assignment* a = doc.Find("path.start");
    if (!a) a = doc.Find("controller.stiffness_adaptation");
    throw ValueError(a ? a->where : section("path"), a ? a->key : "path.start",
                     fmt::format("path.start {:g} s is inside the stiffness adaptation's window and fade-in "
                                 "({:g} + {:g} s): start the path at {:g} s or later",
                                 r.path_start, ctl.stiffness.window_s, ctl.static_fade_in_s,
                                 ctl.stiffness.window_s + ctl.static_fade_in_s));
  }
  constexpr const char* kNames[3] = {"main", "knuckle", "telescope"};
  for (int i = 0; i < 3; ++i) {
    const auto& d = sc.deploy;
    if (!(d.position_max[i] > d.position_min[i])) {
      const Assignment* a = doc.Find("deploy.position_max");
      if (!a) a = doc.Find("deploy.position_min");
      throw ValueError(a ? a->where : section("deploy"), fmt::format("{}[{}]", a ? a->key : "deploy.position_max", i),
                       fmt::format("the {} range [{}, {}] m is empty: position_max must exceed position_min",
                                   kNames[i], d.position_min[i], d.position_max[i]));
    }
  }
  sc.model_path = ResolvePath(sc.model_path, base_dir);
  sc.weights_path = ResolvePath(sc.weights_path, base_dir);
  return sc;
}

}  // namespace crane::scenario
