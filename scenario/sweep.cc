// Sweep files: the base scenario read once into a typed document, each case's
// assignments over it (set:, product, zip, random), every case resolved
// before anything runs (scenario/sweep.h).
#include "scenario/sweep.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/number.h"
#include "scenario/document.h"
#include "scenario/sweep_random.h"

namespace crane::scenario {
namespace {

using namespace sweep_detail;  // Fail, NodeText, the random block

namespace fs = std::filesystem;

// One value of a varied key: a listed node (read through the key table for each case, so
// that an error names the case), or a range's number.
struct Listed {
  YAML::Node node;
  std::optional<double> number;
};

// The decimal places of a number as written ("0.01": 2, "2.5e-3": 4, "1e3": 0); -1 if not plain.
int Decimals(const std::string& text) {
  const auto e = text.find_first_of("eE");
  const auto exponent = e == std::string::npos ? std::optional<long long>(0) : ParseInteger(text.substr(e + 1));
  if (!exponent || std::abs(*exponent) > 400) return -1;
  const std::string mantissa = text.substr(0, e);
  const auto dot = mantissa.find('.');
  const long long places =
      (dot == std::string::npos ? 0 : static_cast<long long>(mantissa.size() - dot - 1)) - *exponent;
  return static_cast<int>(std::max(0LL, places));
}

// The values of one varied key: a list, or a range {from, to, step, end}. A range's value i is
// the decimal from + i step as its text would read (0.3, not 0.30000000000000004): from and step
// as whole numbers of their finest decimal place, which a double holds exactly, divided once by
// the power of ten (IEEE division rounds to the nearest double, as reading the decimal does).
std::vector<Listed> Values(const std::string& file, const std::string& key, const YAML::Node& v) {
  std::vector<Listed> out;
  if (v.IsSequence()) {
    if (v.size() == 0) Fail(file, v, key, "an empty list of values");
    for (const auto& x : v) out.push_back({x, std::nullopt});
    return out;
  }
  if (!v.IsMap()) Fail(file, v, key, "expected a list of values or a range {from, to, step, end}");
  for (const auto& kv : v) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, key, "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "from" && k != "to" && k != "step" && k != "end")
      Fail(file, kv.first, key + "." + k, "unknown key (from, to, step, end)");
  }
  auto num = [&](const char* k) {
    const auto d = v[k] && v[k].IsScalar() ? ParseNumber(v[k].Scalar()) : std::nullopt;
    if (!d) Fail(file, v[k] ? v[k] : v, key + "." + k, "expected a number");
    return *d;
  };
  const double from = num("from"), to = num("to"), step = num("step");
  if (v["end"] && !v["end"].IsScalar()) Fail(file, v["end"], key + ".end", "expected inclusive or exclusive");
  const std::string end = v["end"] ? v["end"].Scalar() : "inclusive";
  if (end != "inclusive" && end != "exclusive") Fail(file, v["end"], key + ".end", "expected inclusive or exclusive");
  if (!(step > 0) || !(to >= from)) Fail(file, v, key, "a range needs step > 0 and to >= from");
  const double count = std::floor((to - from) / step + 1e-9);
  if (!(count <= 100000)) Fail(file, v, key, "more than 100000 values");
  const long n = static_cast<long>(count);
  const int places = std::max(Decimals(v["from"].Scalar()), Decimals(v["step"].Scalar()));
  const double scale = std::pow(10.0, std::clamp(places, 0, 22));  // exact up to 10^22
  const double f = std::round(from * scale), s = std::round(step * scale);
  const bool exact = places >= 0 && places <= 22 && f / scale == from && s / scale == step &&
                     std::abs(f) + static_cast<double>(n) * s <= 9007199254740992.0;  // 2^53: whole numbers exact
  for (long i = 0; i <= n; ++i) {
    const double x = from + i * step;
    const bool at_end = std::abs(x - to) <= 1e-9 * std::max(1.0, std::abs(step));
    if (at_end && end == "exclusive") break;
    out.push_back({YAML::Node(), exact ? (f + static_cast<double>(i) * s) / scale : x});
  }
  if (out.empty()) Fail(file, v, key, "the range has no values");
  return out;
}

// Words joined by dots ("controller.k_pl").
bool IsKeyPath(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  return key.find("..") == std::string::npos;
}

// A key whose path runs through a value ("payload.x"): refused when the sweep is read.
void CheckPath(const std::string& file, const YAML::Node& mark, const std::string& label, const std::string& key) {
  if (!IsKeyPath(key)) Fail(file, mark, label, "not a key path (words joined by dots)");
  for (size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
    const std::string prefix = key.substr(0, dot);
    if (FindKey(prefix) && !IsSection(prefix))
      Fail(file, mark, label, "a part of this key path is not a mapping in the scenario");
  }
}

// What a varied or fixed key is in the case's messages: its key, the line it is on.
struct Varied {
  std::string key;
  Where where;  // the sweep's (or its key set's) file and line; label: the name it is blamed under
};

Sweep ParseSweepUnchecked(const std::string& text, const std::string& path, size_t max_cases,
                          const SweepOptions& options) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: not valid YAML: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
  if (!n.IsMap()) Fail(path, n, "(top level)", "expected a mapping with base, set, product, zip, random");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) Fail(path, kv.first, "(top level)", "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "base" && k != "name" && k != "set" && k != "product" && k != "zip" && k != "random" && k != "spec") {
      Fail(path, kv.first, k, "unknown key (base, name, set, product, zip, random, spec)");
    }
    if (!seen.insert(k).second) Fail(path, kv.first, k, "given twice");
  }
  if (!n["base"] || !n["base"].IsScalar())
    Fail(path, n["base"] ? n["base"] : n, "base", "missing (the base scenario file)");
  const std::string dir = fs::path(path).parent_path().string();
  const std::string base_file = (fs::path(dir) / n["base"].Scalar()).lexically_normal().string();
  const std::string base_dir = fs::path(base_file).parent_path().string();
  YAML::Node base_node;
  std::error_code ec;  // not the throwing overload: `base` is the file's text (a name too long, say)
  try {
    if (!fs::is_regular_file(base_file, ec)) throw YAML::BadFile(base_file);
    base_node = YAML::LoadFile(base_file);
  } catch (const YAML::Exception&) {
    Fail(path, n["base"], "base", fmt::format("cannot read the scenario '{}'", base_file));
  }
  Sweep s;
  s.file = path;
  if (n["name"]) {
    if (!n["name"].IsScalar()) Fail(path, n["name"], "name", "expected one word");
    s.name = n["name"].Scalar();
    if (s.name.empty() || s.name.find_first_of("/\\ .") != std::string::npos) {
      Fail(path, n["name"], "name", fmt::format("'{}' must be one word (no spaces, dots or slashes)", s.name));
    }
  } else {
    s.name = fs::path(path).stem().string();
  }
  // Keys every case fixes (`set:`), over the base's: a study of another base without another file.
  std::vector<std::pair<Varied, YAML::Node>> fixed;
  if (n["set"]) {
    if (!n["set"].IsMap() || n["set"].size() == 0)
      Fail(path, n["set"], "set", "expected a mapping of key path -> value");
    for (const auto& kv : n["set"]) {
      if (!kv.first.IsScalar()) Fail(path, kv.first, "set", "a key must be a scenario key path");
      const auto key = kv.first.as<std::string>();
      CheckPath(path, kv.first, "set." + key, key);
      fixed.push_back({{key, {path, LineOf(kv.first), "set." + key}}, kv.second});
    }
  }
  // A key both fixed and varied: the one would silently undo the other.
  std::vector<Varied> varied;
  auto add_varied = [&](const std::string& file, const YAML::Node& mark, const std::string& key) {
    CheckPath(file, mark, key, key);
    if (std::find(s.varied_keys.begin(), s.varied_keys.end(), key) != s.varied_keys.end())
      Fail(file, mark, key, "varied twice");
    for (const auto& [f, value] : fixed) {
      if (f.key == key) Fail(file, mark, key, fmt::format("varied and fixed by set: (line {})", f.where.line));
    }
    s.varied_keys.push_back(key);
    varied.push_back({key, {file, LineOf(mark), key}});
  };
  // Product keys, then zip keys (equal lengths), in the file's order.
  std::vector<std::vector<Listed>> product, zip;
  for (const char* part : {"product", "zip"}) {
    if (!n[part]) continue;
    if (!n[part].IsMap()) Fail(path, n[part], part, "expected a mapping of key path -> values");
    if (n[part].size() == 0) Fail(path, n[part], part, "is empty (leave it out to run the base alone)");
    for (const auto& kv : n[part]) {
      if (!kv.first.IsScalar()) Fail(path, kv.first, part, "a key must be a scenario key path");
      const auto key = kv.first.as<std::string>();
      add_varied(path, kv.first, key);
      (std::string(part) == "product" ? product : zip)
          .push_back(Values(path, std::string(part) + "." + key, kv.second));
    }
  }
  const size_t zip_n = zip.empty() ? 1 : zip.front().size();
  for (size_t i = 0; i < zip.size(); ++i) {
    if (zip[i].size() != zip_n) {
      Fail(path, n["zip"], "zip." + varied[product.size() + i].key,
           fmt::format("has {} values, the first zip key {}", zip[i].size(), zip_n));
    }
  }
  // Random keys, then: count draws, each crossed with every product x zip case.
  RandomBlock random;
  if (n["random"]) {
    random = ParseRandom(path, n["random"], max_cases);
    ApplyOptions(path, options, random);
    for (size_t i = 0; i < random.keys.size(); ++i) add_varied(random.files[i], random.marks[i], random.keys[i].key);
    s.seed = random.seed;
    for (const auto& rk : random.keys)
      s.random_keys.push_back({rk.key, fmt::format("{} [{}, {}]", rk.kind, rk.a, rk.b)});
  } else if (!options.only.empty() || options.count) {
    throw InputError(fmt::format("{}: --only and --count need a random block, and this sweep has none", path));
  }
  // The spec's own reader is the caller's (studies/spec.h); the base is read once, here.
  Document base;
  try {
    base = ReadDocument(base_node, base_file);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()), e.key());
  }
  const size_t random_n = random.count;
  // Counted in double: in size_t four keys of 65536 values made 2^64 = 0 cases.
  double count = static_cast<double>(zip_n) * static_cast<double>(random_n);
  for (const auto& p : product) count *= static_cast<double>(p.size());
  if (count > static_cast<double>(max_cases))
    Fail(path, n, "(top level)", fmt::format("{} cases, more than {}", count, max_cases));
  const size_t total = static_cast<size_t>(count);
  for (size_t c = 0; c < total; ++c) {
    SweepCase sc;
    sc.id = fmt::format("case-{:04d}", c);
    // The random draw fastest, then the zip's row, then the product keys (the last fastest).
    const size_t draw = c % random_n, row = (c / random_n) % zip_n;
    size_t rest = c / random_n / zip_n;
    std::vector<size_t> pick(product.size());
    for (size_t i = product.size(); i-- > 0;) {
      pick[i] = rest % product[i].size();
      rest /= product[i].size();
    }
    Document doc = base;
    try {
      for (const auto& [f, value] : fixed) {
        for (auto& a : ReadAt(f.key, value, f.where)) doc.Set(std::move(a));
      }
      size_t k = 0;
      auto set = [&](const Listed& v) {
        const Varied& at = varied[k++];
        if (v.number) {
          doc.Set(Assign(at.key, *v.number, at.where));
          sc.varied.push_back({at.key, Text(Value(*v.number))});
        } else {
          for (auto& a : ReadAt(at.key, v.node, at.where)) doc.Set(std::move(a));
          sc.varied.push_back({at.key, NodeText(v.node)});
        }
      };
      for (size_t i = 0; i < product.size(); ++i) set(product[i][pick[i]]);
      for (const auto& values : zip) set(values[row]);
      for (const auto& rk : random.keys) set({YAML::Node(), Draw(rk, random.seed, draw)});
      sc.scenario = Resolve(doc, base_dir);
    } catch (const ValueError& e) {
      // A value the sweep gives is blamed on the sweep's line alone; the base's on the base's.
      const Where& w = e.where();
      if (w.label.empty()) throw InputError(fmt::format("{}: {}: {}", path, sc.id, e.what()), e.key());
      const std::string own = w.label == e.key() || w.label == "set." + e.key() ? "" : e.key() + ": ";
      throw InputError::At(w.file, w.line, w.label, fmt::format("{}: {}{}", sc.id, own, e.reason()));
    }
    sc.scenario.run.name = sc.id;
    s.cases.push_back(std::move(sc));
  }
  return s;
}

}  // namespace

Sweep LoadSweepCases(const std::string& path, const SweepOptions& options) {
  std::ifstream f;
  std::error_code ec;  // the non-throwing overload: a name too long for the OS is "cannot open", not filesystem_error
  if (fs::is_regular_file(path, ec)) f.open(path);
  if (!f.is_open()) throw InputError(fmt::format("{}: cannot open the sweep file", path));
  std::stringstream text;
  text << f.rdbuf();
  return ParseSweepCases(text.str(), path, 100000, options);
}

Sweep ParseSweepCases(const std::string& text, const std::string& path, size_t max_cases,
                      const SweepOptions& options) {
  try {
    return ParseSweepUnchecked(text, path, max_cases, options);
  } catch (const YAML::Exception& e) {  // a shape the checks did not foresee
    throw InputError(fmt::format("{}:{}: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
}

}  // namespace crane::scenario
