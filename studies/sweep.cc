// Sweep files: a base scenario, the keys to vary (lists, ranges, product, zip, random draws) and
// the acceptance; every case expanded and parsed before anything runs (studies/batch.h).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <set>
#include <sstream>

#include "core/number.h"
#include "core/random.h"
#include "sim/model.h"
#include "studies/batch.h"
#include "studies/sweep_random.h"

namespace crane::studies {
namespace {

using namespace sweep_detail;  // Fail, Text, the random block

namespace fs = std::filesystem;
using sim::ModelError;


// The values of one varied key: a list, or a range {from, to, step, end}.
std::vector<YAML::Node> Values(const std::string& file, const std::string& key, const YAML::Node& v) {
  std::vector<YAML::Node> out;
  if (v.IsSequence()) {
    if (v.size() == 0) Fail(file, v, key, "an empty list of values");
    for (const auto& x : v) out.push_back(x);
    return out;
  }
  if (!v.IsMap()) Fail(file, v, key, "expected a list of values or a range {from, to, step, end}");
  for (const auto& kv : v) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, key, "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "from" && k != "to" && k != "step" && k != "end") Fail(file, kv.first, key + "." + k, "unknown key (from, to, step, end)");
  }
  auto num = [&](const char* k) {
    const auto d = v[k] && v[k].IsScalar() ? ParseNumber(v[k].Scalar()) : std::nullopt;
    if (!d) Fail(file, v[k] ? v[k] : v, key + "." + k, "expected a number");
    return *d;
  };
  const double from = num("from"), to = num("to"), step = num("step");
  if (v["end"] && !v["end"].IsScalar()) Fail(file, v["end"], key + ".end", "expected inclusive or exclusive");
  const std::string end = v["end"] ? v["end"].as<std::string>() : "inclusive";
  if (end != "inclusive" && end != "exclusive") Fail(file, v["end"], key + ".end", "expected inclusive or exclusive");
  if (!(step > 0) || !(to >= from)) Fail(file, v, key, "a range needs step > 0 and to >= from");
  const double count = std::floor((to - from) / step + 1e-9);
  if (!(count <= 100000)) Fail(file, v, key, "more than 100000 values");
  const long n = static_cast<long>(count);
  for (long i = 0; i <= n; ++i) {
    const double x = from + i * step;
    const bool at_end = std::abs(x - to) <= 1e-9 * std::max(1.0, std::abs(step));
    if (at_end && end == "exclusive") break;
    out.push_back(YAML::Node(fmt::format("{:.12g}", x)));  // 0.3, not 0.30000000000000004
  }
  if (out.empty()) Fail(file, v, key, "the range has no values");
  return out;
}

// The key path's parts ("controller.k_pl" -> controller, k_pl); empty if malformed.
std::vector<std::string> Parts(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream s(key);
  for (std::string p; std::getline(s, p, '.');) {
    if (p.empty()) return {};
    parts.push_back(p);
  }
  if (key.empty() || key.back() == '.') return {};
  return parts;
}

// Sets key (a path of mappings) in root; false if a part on the way is not a mapping.
bool SetPath(YAML::Node root, const std::vector<std::string>& parts, const YAML::Node& value) {
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next.IsDefined() && !next.IsNull() && !next.IsMap()) return false;
    chain.push_back(next);
  }
  if (chain.back().IsDefined() && !chain.back().IsNull() && !chain.back().IsMap()) return false;
  chain.back()[parts.back()] = YAML::Clone(value);
  return true;
}



std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

namespace {
Sweep ParseSweepUnchecked(const std::string& text, const std::string& path, size_t max_cases, const SweepOptions& options);
}

Sweep LoadSweep(const std::string& path, const SweepOptions& options) {
  std::ifstream f;
  std::error_code ec;  // the non-throwing overload: a name too long for the OS is "cannot open", not filesystem_error
  if (fs::is_regular_file(path, ec)) f.open(path);
  if (!f.is_open()) throw ScenarioError(fmt::format("{}: cannot open the sweep file", path));
  std::stringstream text;
  text << f.rdbuf();
  return ParseSweep(text.str(), path, 100000, options);
}

Sweep ParseSweep(const std::string& text, const std::string& path, size_t max_cases, const SweepOptions& options) {
  try {
    return ParseSweepUnchecked(text, path, max_cases, options);
  } catch (const YAML::Exception& e) {  // a shape the checks did not foresee
    throw ScenarioError(fmt::format("{}:{}: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
}

namespace {
Sweep ParseSweepUnchecked(const std::string& text, const std::string& path, size_t max_cases, const SweepOptions& options) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("{}:{}: not valid YAML: {}", path, std::max(1, e.mark.line + 1), e.msg));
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
  if (!n["base"] || !n["base"].IsScalar()) Fail(path, n["base"] ? n["base"] : n, "base", "missing (the base scenario file)");
  const std::string dir = fs::path(path).parent_path().string();
  const std::string base_file = (fs::path(dir) / n["base"].Scalar()).lexically_normal().string();
  std::string base_text;
  std::error_code ec;  // not the throwing overload: `base` is the file's text (a name too long, say)
  const bool base_found = fs::is_regular_file(base_file, ec);
  if (base_found) base_text = ReadAll(base_file);
  YAML::Node base;
  try {
    if (!base_found) throw YAML::BadFile(base_file);
    base = YAML::Load(base_text);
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
  if (n["spec"]) s.spec = ParseSpec(path, n["spec"]);
  // Keys every case fixes (`set:`), over the base's: a study of another base without another file.
  struct Fixed {
    std::string key;
    std::vector<std::string> parts;
    YAML::Node mark, value;
  };
  std::vector<Fixed> fixed;
  if (n["set"]) {
    if (!n["set"].IsMap() || n["set"].size() == 0) Fail(path, n["set"], "set", "expected a mapping of key path -> value");
    for (const auto& kv : n["set"]) {
      if (!kv.first.IsScalar()) Fail(path, kv.first, "set", "a key must be a scenario key path");
      const auto key = kv.first.as<std::string>();
      if (Parts(key).empty()) Fail(path, kv.first, "set." + key, "not a key path (words joined by dots)");
      fixed.push_back({key, Parts(key), kv.first, kv.second});
    }
  }
  // A key both fixed and varied: the one would silently undo the other.
  auto check_not_fixed = [&](const std::string& file, const YAML::Node& mark, const std::string& key) {
    for (const auto& f : fixed) {
      if (f.key == key) Fail(file, mark, key, fmt::format("varied and fixed by set: (line {})", LineOf(f.mark)));
    }
  };
  // Product keys, then zip keys (equal lengths), in the file's order.
  std::vector<std::pair<std::string, std::vector<YAML::Node>>> product, zip;
  std::vector<YAML::Node> marks;
  std::vector<std::string> mark_files;  // the file each mark is in (a key set's, or the sweep's)
  std::vector<std::vector<std::string>> parts;
  for (const char* part : {"product", "zip"}) {
    if (!n[part]) continue;
    if (!n[part].IsMap()) Fail(path, n[part], part, "expected a mapping of key path -> values");
    if (n[part].size() == 0) Fail(path, n[part], part, "is empty (leave it out to run the base alone)");
    for (const auto& kv : n[part]) {
      if (!kv.first.IsScalar()) Fail(path, kv.first, part, "a key must be a scenario key path");
      const auto key = kv.first.as<std::string>();
      if (Parts(key).empty()) Fail(path, kv.first, key, "not a key path (words joined by dots)");
      if (std::find(s.varied_keys.begin(), s.varied_keys.end(), key) != s.varied_keys.end()) {
        Fail(path, kv.first, key, "varied twice");
      }
      check_not_fixed(path, kv.first, key);
      s.varied_keys.push_back(key);
      marks.push_back(kv.first);
      mark_files.push_back(path);
      parts.push_back(Parts(key));
      (std::string(part) == "product" ? product : zip).push_back({key, Values(path, std::string(part) + "." + key, kv.second)});
    }
  }
  size_t zip_n = zip.empty() ? 1 : zip.front().second.size();
  for (const auto& [key, values] : zip) {
    if (values.size() != zip_n) Fail(path, n["zip"], "zip." + key, fmt::format("has {} values, the first zip key {}", values.size(), zip_n));
  }
  // Random keys, then: count draws, each crossed with every product x zip case.
  RandomBlock random;
  if (n["random"]) {
    random = ParseRandom(path, n["random"], max_cases);
    ApplyOptions(path, options, random);
    for (size_t i = 0; i < random.keys.size(); ++i) {
      const std::string& key = random.keys[i].key;
      const std::string& file = random.files[i];
      if (Parts(key).empty()) Fail(file, random.marks[i], key, "not a key path (words joined by dots)");
      if (std::find(s.varied_keys.begin(), s.varied_keys.end(), key) != s.varied_keys.end()) {
        Fail(file, random.marks[i], key, "varied twice");
      }
      check_not_fixed(file, random.marks[i], key);
      s.varied_keys.push_back(key);
      marks.push_back(random.marks[i]);
      mark_files.push_back(file);
      parts.push_back(Parts(key));
    }
    s.seed = random.seed;
    for (const auto& rk : random.keys) s.random_keys.push_back({rk.key, fmt::format("{} [{}, {}]", rk.kind, rk.a, rk.b)});
  } else if (!options.only.empty() || options.count) {
    throw ScenarioError(fmt::format("{}: --only and --count need a random block, and this sweep has none", path));
  }
  const size_t random_n = random.count;
  // Counted in double: in size_t four keys of 65536 values made 2^64 = 0 cases.
  double count = static_cast<double>(zip_n) * static_cast<double>(random_n);
  for (const auto& p : product) count *= static_cast<double>(p.second.size());
  if (count > static_cast<double>(max_cases)) Fail(path, n, "(top level)", fmt::format("{} cases, more than {}", count, max_cases));
  const size_t total = static_cast<size_t>(count);
  for (size_t c = 0; c < total; ++c) {
    YAML::Node node = YAML::Load(base_text);  // a fresh parse keeps the base's line numbers
    SweepCase sc;
    sc.id = fmt::format("case-{:04d}", c);
    // The random draw fastest, then the zip's row, then the product keys.
    const size_t draw = c % random_n, row = (c / random_n) % zip_n;
    size_t rest = c / random_n / zip_n;
    // The last product key varies fastest.
    std::vector<size_t> pick(product.size());
    for (size_t i = product.size(); i-- > 0;) {
      pick[i] = rest % product[i].second.size();
      rest /= product[i].second.size();
    }
    for (const auto& f : fixed) {
      if (!SetPath(node, f.parts, f.value)) Fail(path, f.mark, "set." + f.key, "a part of this key path is not a mapping in the scenario");
    }
    size_t k = 0;
    auto set = [&](const std::string& key, const YAML::Node& v) {
      if (!SetPath(node, parts[k], v)) Fail(mark_files[k], marks[k], key, "a part of this key path is not a mapping in the scenario");
      sc.varied.push_back({key, Text(v)});
      ++k;
    };
    for (size_t i = 0; i < product.size(); ++i) set(product[i].first, product[i].second[pick[i]]);
    for (const auto& [key, values] : zip) set(key, values[row]);
    for (const auto& rk : random.keys) set(rk.key, YAML::Node(Draw(rk, random.seed, draw)));
    try {
      sc.scenario = ParseScenario(node, base_file, fs::path(base_file).parent_path().string());
    } catch (const ScenarioError& e) {
      // An error in a fixed or varied value points at the sweep's key; anything else at the base file.
      auto about = [&](const std::string& vk) {
        const std::string& ek = e.key();
        return ek == vk || ek.rfind(vk + ".", 0) == 0 || ek.rfind(vk + "[", 0) == 0 ||
               (ek.size() < vk.size() && vk.rfind(ek + ".", 0) == 0);
      };
      for (size_t i = 0; i < s.varied_keys.size(); ++i) {
        if (about(s.varied_keys[i])) Fail(mark_files[i], marks[i], s.varied_keys[i], fmt::format("{}: {}", sc.id, e.what()));
      }
      for (const auto& f : fixed) {
        if (about(f.key)) Fail(path, f.mark, "set." + f.key, fmt::format("{}: {}", sc.id, e.what()));
      }
      throw ScenarioError(fmt::format("{}: {}: {}", path, sc.id, e.what()), e.key());
    }
    sc.scenario.run.name = sc.id;
    s.cases.push_back(std::move(sc));
  }
  return s;
}
}  // namespace

Shard ParseShard(const std::string& text) {
  if (!text.empty()) {
    const auto slash = text.find('/');
    const auto i = slash == std::string::npos ? std::nullopt : ParseInteger(std::string_view(text).substr(0, slash));
    const auto n = slash == std::string::npos ? std::nullopt : ParseInteger(std::string_view(text).substr(slash + 1));
    if (!i || !n || *n < 1 || *i < 1 || *i > *n || *n > 1000000) {
      throw InputError(fmt::format("--shard {}: expected I/N with 1 <= I <= N", text));
    }
    return {static_cast<int>(*i), static_cast<int>(*n)};
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return {};
  // Each variable whole digits (core/number.h), or the batch refuses to start: a garbled one must
  // not run shard 1 of 1 (every case) on every task of the array.
  auto variable = [](const char* name, long long fallback) {
    const char* v = std::getenv(name);
    if (!v) return fallback;
    const auto x = ParseInteger(v);
    if (!x || *x < 0 || *x > 1000000) {
      throw ScenarioError(fmt::format("{}='{}': expected a whole number in [0, 1000000]", name, v));
    }
    return *x;
  };
  const long long task = variable("SLURM_ARRAY_TASK_ID", 0), lo = variable("SLURM_ARRAY_TASK_MIN", 0),
                  n = variable("SLURM_ARRAY_TASK_COUNT", 1);
  if (n < 1 || task - lo < 0 || task - lo >= n) {
    throw InputError(fmt::format("SLURM_ARRAY_TASK_ID {} does not fit SLURM_ARRAY_TASK_COUNT {} (min {})", task, n, lo));
  }
  return {static_cast<int>(task - lo + 1), static_cast<int>(n)};
}

}  // namespace crane::studies
