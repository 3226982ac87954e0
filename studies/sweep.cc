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

#include "core/random.h"
#include "sim/model.h"
#include "studies/batch.h"

namespace crane::studies {
namespace {

namespace fs = std::filesystem;
using sim::ModelError;

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& what) {
  throw ScenarioError(fmt::format("{}:{}: {}: {}", file, LineOf(at), key, what), key);
}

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
    double d = 0;
    if (!v[k] || !YAML::convert<double>::decode(v[k], d) || !std::isfinite(d)) {
      Fail(file, v[k] ? v[k] : v, key + "." + k, "expected a number");
    }
    return d;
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

std::string Text(const YAML::Node& v) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::Flow << v;
  return e.c_str();
}

// The random block's generator: counter-based, so that draw r of key K is a function of
// (seed, K, r) alone, whatever the order in which cases are expanded, run or sharded. Each
// 64-bit word is SplitMix64's finalizer applied to a mix of the seed, the key's FNV-1a hash, the
// draw and the word's number; integer arithmetic only, the same on every platform (core/random.h).
uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}
uint64_t Word(uint64_t seed, const std::string& key, uint64_t draw, uint64_t j) {
  return SplitMix64(SplitMix64(SplitMix64(seed) ^ Fnv1a(key)) ^ SplitMix64(draw * 2 + j));
}

struct RandomKey {
  std::string key, kind;  // kind: uniform, normal or integer
  double a = 0, b = 0;    // [a, b], or mean and standard deviation
};

// Draw r of a random key, as written into the case's scenario: 12 significant digits, like a
// range's values. Uniform: a + (b - a) u with u = Unit53(word 0), in [a, b]. Normal: Box-Muller,
// mean + sd sqrt(-2 ln u1) cos(2 pi u2) with u1 = 1 - Unit53(word 0) in (0, 1] and u2 = Unit53(word 1);
// std::log, std::cos and std::sqrt are the only library functions (not the standard library's
// distributions, whose algorithms differ between implementations).
std::string Draw(const RandomKey& k, uint64_t seed, uint64_t r) {
  double x;
  if (k.kind == "integer") {  // a + floor((b - a + 1) u): each whole number of [a, b] alike (a seed, say)
    const double n = k.b - k.a + 1.0;
    return fmt::format("{:.0f}", std::min(k.b, k.a + std::floor(n * Unit53(Word(seed, k.key, r, 0)))));
  }
  if (k.kind == "uniform") {
    x = std::clamp(k.a + (k.b - k.a) * Unit53(Word(seed, k.key, r, 0)), k.a, k.b);
  } else {
    const double u1 = 1.0 - Unit53(Word(seed, k.key, r, 0)), u2 = Unit53(Word(seed, k.key, r, 1));
    x = k.a + k.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  return fmt::format("{:.12g}", x);
}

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

// The keys of one mapping KEY -> {distribution: [x, y]}, appended to b; `file` for messages.
void ParseRandomKeys(const std::string& file, const YAML::Node& keys, const std::string& at_keys, RandomBlock& b) {
  if (!keys.IsMap() || keys.size() == 0) Fail(file, keys, at_keys.empty() ? "(top level)" : at_keys, "expected a mapping of key path -> {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}");
  for (const auto& kv : keys) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, at_keys.empty() ? "(top level)" : at_keys, "a key must be a scenario key path");
    RandomKey rk;
    rk.key = kv.first.as<std::string>();
    const std::string at = at_keys.empty() ? rk.key : at_keys + "." + rk.key;
    for (size_t i = 0; i < b.keys.size(); ++i) {
      if (b.keys[i].key == rk.key) Fail(file, kv.first, at, fmt::format("drawn twice (also {}:{})", b.files[i], LineOf(b.marks[i])));
    }
    const YAML::Node& d = kv.second;
    if (!d.IsMap() || d.size() != 1 || !d.begin()->first.IsScalar()) {
      Fail(file, d.IsDefined() ? d : kv.first, at, "expected {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}");
    }
    rk.kind = d.begin()->first.Scalar();
    const YAML::Node v = d.begin()->second;  // a copy: the iterator holding the pair is a temporary
    if (rk.kind != "uniform" && rk.kind != "normal" && rk.kind != "integer") {
      Fail(file, d.begin()->first, at + "." + rk.kind, "unknown distribution (uniform, normal, integer)");
    }
    const std::string what = rk.kind == "normal" ? "[mean, sd]" : "[a, b]";
    double x[2];
    if (!v.IsSequence() || v.size() != 2) Fail(file, v, at + "." + rk.kind, "expected a list of 2 numbers " + what);
    for (int i = 0; i < 2; ++i) {
      if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], x[i]) || !std::isfinite(x[i])) {
        Fail(file, v[i], at + "." + rk.kind, fmt::format("expected a number, found '{}'", Text(v[i])));
      }
    }
    rk.a = x[0];
    rk.b = x[1];
    if (rk.kind == "uniform" && !(rk.a < rk.b)) Fail(file, v, at + ".uniform", fmt::format("needs a < b, found [{}, {}]", rk.a, rk.b));
    if (rk.kind == "normal" && !(rk.b >= 0)) Fail(file, v, at + ".normal", fmt::format("needs sd >= 0, found {}", rk.b));
    if (rk.kind == "integer" && !(rk.a == std::floor(rk.a) && rk.b == std::floor(rk.b) && rk.a <= rk.b &&
                                  rk.a >= 0 && rk.b <= 9007199254740992.0)) {
      Fail(file, v, at + ".integer", fmt::format("needs whole numbers 0 <= a <= b <= 2^53, found [{}, {}]", rk.a, rk.b));
    }
    b.keys.push_back(rk);
    b.marks.push_back(kv.first);
    b.files.push_back(file);
  }
}

RandomBlock ParseRandom(const std::string& file, const YAML::Node& n, size_t max_cases) {
  RandomBlock b;
  if (!n.IsMap()) Fail(file, n, "random", "expected a mapping {count, seed, keys_from, keys}");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, "random", "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "count" && k != "seed" && k != "keys" && k != "keys_from") {
      Fail(file, kv.first, "random." + k, "unknown key (count, seed, keys_from, keys)");
    }
  }
  // Whole numbers as digits only: "1e3", "-1", "0x10" and "3.0" are errors, not conversions.
  auto whole = [&](const char* k, const char* what) {
    const YAML::Node v = n[k];
    if (!v) Fail(file, n, std::string("random.") + k, fmt::format("missing ({})", what));
    const std::string t = v.IsScalar() ? v.Scalar() : "";
    errno = 0;
    char* end = nullptr;
    const unsigned long long x = t.empty() ? 0 : std::strtoull(t.c_str(), &end, 10);
    if (t.empty() || t.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE || *end) {
      Fail(file, v, std::string("random.") + k, fmt::format("expected {}, found '{}'", what, v.IsScalar() ? t : Text(v)));
    }
    return static_cast<uint64_t>(x);
  };
  const uint64_t count = whole("count", "a whole number of draws");
  if (count < 1 || count > max_cases) {
    Fail(file, n["count"], "random.count", fmt::format("{} is outside [1, {}]", count, max_cases));
  }
  b.count = static_cast<size_t>(count);
  b.seed = whole("seed", "a whole number in [0, 2^64 - 1]");
  if (n["keys_from"]) {
    const YAML::Node f = n["keys_from"];
    if (!f.IsScalar() || f.Scalar().empty()) Fail(file, f, "random.keys_from", "expected a file name");
    const std::string set = (fs::path(file).parent_path() / f.Scalar()).lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(set, ec)) Fail(file, f, "random.keys_from", fmt::format("cannot read '{}'", set));
    YAML::Node keys;
    try {
      keys = YAML::LoadFile(set);
    } catch (const YAML::Exception& e) {
      throw ScenarioError(fmt::format("{}:{}: not valid YAML: {}", set, std::max(1, e.mark.line + 1), e.msg), "random.keys_from");
    }
    ParseRandomKeys(set, keys, "", b);
  }
  if (n["keys"]) ParseRandomKeys(file, n["keys"], "random.keys", b);
  if (b.keys.empty()) Fail(file, n, "random.keys", "missing (the keys to draw and their distributions, or keys_from)");
  return b;
}


// --only KEY: that random key alone is drawn, every other stays at the base's value (one key at a
// time); --count N: the first N draws (the same cranes as the whole study's first N).
void ApplyOptions(const std::string& path, const SweepOptions& o, RandomBlock& b) {
  if (!o.only.empty()) {
    std::string known;
    for (size_t i = 0; i < b.keys.size(); ++i) {
      if (b.keys[i].key == o.only) {
        b.keys = {b.keys[i]}, b.marks = {b.marks[i]}, b.files = {b.files[i]};
        known.clear();
        break;
      }
      known += (known.empty() ? "" : ", ") + b.keys[i].key;
    }
    if (!known.empty()) throw ScenarioError(fmt::format("{}: --only {}: not a random key of this sweep (its keys: {})", path, o.only, known));
  }
  if (o.count) b.count = o.count;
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
  if (!n.IsMap()) Fail(path, n, "(top level)", "expected a mapping with base, product, zip, random");
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) Fail(path, kv.first, "(top level)", "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "base" && k != "name" && k != "product" && k != "zip" && k != "random" && k != "spec") {
      Fail(path, kv.first, k, "unknown key (base, name, product, zip, random, spec)");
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
      // An error in a varied value points at the sweep's key; anything else at the base file.
      for (size_t i = 0; i < s.varied_keys.size(); ++i) {
        const std::string& vk = s.varied_keys[i];
        const std::string& ek = e.key();
        if (ek == vk || ek.rfind(vk + ".", 0) == 0 || ek.rfind(vk + "[", 0) == 0 ||
            (ek.size() < vk.size() && vk.rfind(ek + ".", 0) == 0)) {
          Fail(mark_files[i], marks[i], vk, fmt::format("{}: {}", sc.id, e.what()));
        }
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
  Shard s;
  if (!text.empty()) {
    int i = 0, n = 0;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &extra) != 2 || n < 1 || i < 1 || i > n) {
      throw ModelError(fmt::format("--shard {}: expected I/N with 1 <= I <= N", text));
    }
    return {i, n};
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return s;
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const int task = std::atoi(id), lo = min ? std::atoi(min) : 0, n = count ? std::atoi(count) : 1;
  if (n < 1 || task - lo < 0 || task - lo >= n) {
    throw ModelError(fmt::format("SLURM_ARRAY_TASK_ID {} does not fit SLURM_ARRAY_TASK_COUNT {} (min {})", task, n, lo));
  }
  return {task - lo + 1, n};
}


}  // namespace crane::studies
