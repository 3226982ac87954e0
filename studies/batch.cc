#include "studies/batch.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/parallel.h"
#include "core/random.h"
#include "core/atomic_file.h"
#include "sim/model.h"
#include "studies/paper_experiments.h"
#include "studies/statistics.h"

namespace crane::studies {

using namespace crane::sim;  // the plant
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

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

// The random block: {count: N, seed: S, keys: {KEY: {uniform: [a, b]} | {normal: [mean, sd]} | {integer: [a, b]}}}.
struct RandomBlock {
  size_t count = 1;
  uint64_t seed = 0;
  std::vector<RandomKey> keys;
  std::vector<YAML::Node> marks;
};

RandomBlock ParseRandom(const std::string& file, const YAML::Node& n, size_t max_cases) {
  RandomBlock b;
  if (!n.IsMap()) Fail(file, n, "random", "expected a mapping {count, seed, keys}");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, "random", "a key must be a plain word");
    const auto k = kv.first.as<std::string>();
    if (k != "count" && k != "seed" && k != "keys") Fail(file, kv.first, "random." + k, "unknown key (count, seed, keys)");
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
  const YAML::Node keys = n["keys"];
  if (!keys) Fail(file, n, "random.keys", "missing (the keys to draw and their distributions)");
  if (!keys.IsMap() || keys.size() == 0) Fail(file, keys, "random.keys", "expected a mapping of key path -> {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}");
  for (const auto& kv : keys) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, "random.keys", "a key must be a scenario key path");
    RandomKey rk;
    rk.key = kv.first.as<std::string>();
    const std::string at = "random.keys." + rk.key;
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
  }
  return b;
}

void WriteAtomic(const std::string& path, const std::string& text) {
  io::WriteFileAtomically(path, text);
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The batch table: the varied keys, then the metrics.
// summary.json: {sweep, rows, statistics}; the statistics from studies/statistics.h.
ordered_json WriteTables(const std::string& sweep, const ordered_json& rows, const std::vector<std::string>& keys,
                         const std::string& dir, std::string& csv_path, std::string& json_path,
                         std::vector<std::string>& out_of_spec) {
  std::vector<std::string> columns{"ok", "verdict", "verdict_reason", "in_spec", "spec_failures", "failure"};
  for (const auto& m : RowMetrics()) columns.push_back(m);
  columns.push_back("null_reasons");
  std::string csv = "case";
  for (const auto& k : keys) csv += "," + k;
  for (const auto& m : columns) csv += "," + m;
  csv += "\n";
  auto quoted = [](const std::string& s) {  // CSV: a field in quotes, quotes doubled
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (const auto& r : rows) {
    csv += r["case"].get<std::string>();
    for (const auto& k : keys) csv += "," + quoted(r["varied"].value(k, std::string()));
    for (const auto& m : columns) {
      const auto& v = r.contains(m) ? r[m] : ordered_json(nullptr);
      csv += ',';  // appended piecewise: "\"" + string + "\"" here set off GCC 12's false -Wrestrict
      if (m == "null_reasons" && v.is_object()) {
        std::string all;
        for (const auto& [k, why] : v.items()) all += (all.empty() ? "" : "; ") + k + ": " + why.get<std::string>();
        csv += quoted(all);
      } else if (v.is_string()) {
        csv += quoted(v.get<std::string>());
      } else if (!v.is_null()) {
        csv += v.dump();
      }
    }
    csv += "\n";
  }
  csv_path = dir + "/summary.csv";
  json_path = dir + "/summary.json";
  WriteAtomic(csv_path, csv);
  // Cases per verdict, and the cases out of spec.
  ordered_json verdicts = ordered_json::object();
  for (const char* v : {"settled", "limit_cycle", "diverged", "not_settled", "faulted"}) verdicts[v] = 0;
  out_of_spec.clear();
  for (const auto& r : rows) {
    const std::string v = r.value("verdict", std::string("faulted"));
    verdicts[v] = verdicts.value(v, 0) + 1;
    if (!r.value("in_spec", false)) {
      out_of_spec.push_back(fmt::format("{}: {}", r["case"].get<std::string>(), r.value("spec_failures", std::string("no spec result"))));
    }
  }
  ordered_json summary = {{"sweep", sweep},
                          {"rows", rows},
                          {"verdicts", verdicts},
                          {"out_of_spec", {{"count", out_of_spec.size()}, {"cases", out_of_spec}}},
                          {"statistics", Statistics(rows)}};
  WriteAtomic(json_path, summary.dump(2) + "\n");
  return summary["statistics"];
}

}  // namespace

namespace {
Sweep ParseSweepUnchecked(const std::string& text, const std::string& path, size_t max_cases);
}

Sweep LoadSweep(const std::string& path) {
  std::ifstream f;
  std::error_code ec;  // the non-throwing overload: a name too long for the OS is "cannot open", not filesystem_error
  if (fs::is_regular_file(path, ec)) f.open(path);
  if (!f.is_open()) throw ScenarioError(fmt::format("{}: cannot open the sweep file", path));
  std::stringstream text;
  text << f.rdbuf();
  return ParseSweep(text.str(), path);
}

Sweep ParseSweep(const std::string& text, const std::string& path, size_t max_cases) {
  try {
    return ParseSweepUnchecked(text, path, max_cases);
  } catch (const YAML::Exception& e) {  // a shape the checks did not foresee
    throw ScenarioError(fmt::format("{}:{}: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
}

namespace {
Sweep ParseSweepUnchecked(const std::string& text, const std::string& path, size_t max_cases) {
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
    for (size_t i = 0; i < random.keys.size(); ++i) {
      const std::string& key = random.keys[i].key;
      if (Parts(key).empty()) Fail(path, random.marks[i], key, "not a key path (words joined by dots)");
      if (std::find(s.varied_keys.begin(), s.varied_keys.end(), key) != s.varied_keys.end()) {
        Fail(path, random.marks[i], key, "varied twice");
      }
      s.varied_keys.push_back(key);
      marks.push_back(random.marks[i]);
      parts.push_back(Parts(key));
    }
    s.seed = random.seed;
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
      if (!SetPath(node, parts[k], v)) Fail(path, marks[k], key, "a part of this key path is not a mapping in the scenario");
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
          Fail(path, marks[i], vk, fmt::format("{}: {}", sc.id, e.what()));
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

namespace {

// A reference run's results that a case's metrics need.
struct Reference {
  double final_z = NAN;  // [m]
  DecayFit decay;
  metrics::RunVerdict verdict = metrics::Failed(metrics::Verdict::kFaulted, "the reference run could not run");
};

// A case's verdict and metrics; a metric that cannot be determined is null, with its reason in
// null_reasons.
void FillRow(ordered_json& row, const RunResult& r, const RunSpec& spec, const Reference& unloaded,
             const std::optional<Reference>& uncompensated) {
  ordered_json nulls = ordered_json::object();
  auto put = [&](const char* key, double v, const std::string& reason) {
    if (std::isfinite(v)) {
      row[key] = v;
    } else {
      row[key] = nullptr;
      if (!reason.empty()) nulls[key] = reason;
    }
  };
  row["ok"] = r.verdict.ok();
  row["verdict"] = metrics::VerdictName(r.verdict.verdict);
  row["verdict_reason"] = r.verdict.reason;
  row["failure"] = r.completed ? ordered_json(nullptr) : ordered_json(r.failure);
  const std::string incomplete = r.completed ? "" : "the run did not complete";
  const double zf = FinalTipZ(r);
  put("final_tip_z_m", zf, incomplete);
  put("final_tip_range_mm", FinalTipRangeMm(r), incomplete);
  // The paper's static metrics (studies/experiment.h): only between settled runs.
  const Judged unc_judged = uncompensated ? Judged{"the uncompensated reference run", uncompensated->final_z,
                                                   uncompensated->verdict}
                                           : Judged{};
  const StaticComparison st = CompareStatic({"this run", zf, r.verdict}, {"the unloaded reference run", unloaded.final_z, unloaded.verdict},
                                            uncompensated ? &unc_judged : nullptr, spec.verdict.band);
  put("static_deflection_mm", st.deflection_mm, st.deflection_null);
  if (uncompensated) {
    put("reduction_pct", st.reduction_pct, st.reduction_null);
  } else {
    row["reduction_pct"] = nullptr;  // no compensator: nothing to reduce
  }
  // After an impulse: the decay's damping ratio, and, compensated, over the same plant's
  // uncompensated (the dynamic compensator's gain in damping).
  const DecayFit decay = ImpulseDecay(r, spec);
  const bool impulse = spec.impulse.has_value();
  put("damping_ratio", decay.damping_ratio, impulse ? decay.damping_reason : "");
  const double unc_zeta = uncompensated ? uncompensated->decay.damping_ratio : NAN;
  put("uncompensated_damping_ratio", unc_zeta, impulse && uncompensated ? uncompensated->decay.damping_reason : "");
  std::string gwhy;
  if (impulse && uncompensated) gwhy = !decay.damping_reason.empty() ? "damping_ratio is null" : (!std::isfinite(unc_zeta) ? "uncompensated_damping_ratio is null" : "");
  put("damping_gain", decay.damping_ratio / unc_zeta, gwhy);
  put("settling_time_s", decay.settling_time_s, impulse ? decay.settling_reason : "");
  // The tip's damped frequency after the impulse (the fit's), and the bandpass centre the
  // controller ended with (eq. 54, or identified online): how well the identification found the mode.
  put("ringing_omega_rad_s", decay.omega_d, impulse ? "no damped mode in the response" : "");
  put("bandpass_omega_rad_s", r.omega_f.empty() ? NAN : r.omega_f.back(), "");
  put("limit_cycle_amplitude_mm", r.verdict.amplitude * 1e3, "");
  put("limit_cycle_period_s", r.verdict.period, "");
  row["simulated_s"] = r.simulated_s;
  row["null_reasons"] = nulls;
}

}  // namespace

BatchReport RunBatch(const Sweep& sweep, const BatchOptions& o) {
  BatchReport report;
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(sweep.cases.size()); ++i)
    if (o.shard.Owns(i)) mine.push_back(i);
  report.total = static_cast<int>(mine.size());

  // One compiled model and one estimator per distinct file, shared read-only.
  // (A case with other hydraulic parameters compiles its own: cached by file and overrides.)
  std::map<std::string, ModelPtr> models;
  std::map<std::string, std::unique_ptr<controller::DeflectionEstimator>> estimators;
  auto model_key = [](const Scenario& sc) {
    std::string k = sc.model_path.empty() ? DefaultModelPath() : sc.model_path;
    for (const auto& [inst, cfg] : sc.run.plugin_overrides)
      for (const auto& [key, value] : cfg) k += "|" + inst + "." + key + "=" + value;
    return k;
  };
  for (int i : mine) {
    const auto& sc = sweep.cases[i].scenario;
    const std::string m = sc.model_path.empty() ? DefaultModelPath() : sc.model_path;
    if (!models.count(model_key(sc))) models[model_key(sc)] = LoadModel(m, sc.run.plugin_overrides);
    if (sc.run.controller.static_compensation) {
      const std::string w = sc.Weights();
      if (!estimators.count(w)) estimators[w] = std::make_unique<controller::DeflectionEstimator>(controller::DeflectionEstimator::Load(w));
    }
  }

  // Everything is loaded: now the output folder, and what it holds.
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  ordered_json manifest = {{"sweep", sweep.name}, {"file", sweep.file}, {"cases", sweep.cases.size()},
                           {"shard", fmt::format("{}/{}", o.shard.index, o.shard.count)}, {"varied", sweep.varied_keys},
                           {"spec", SpecJson(sweep.spec)}};
  ordered_json ids = ordered_json::array();
  for (int i : mine) ids.push_back(sweep.cases[i].id);
  if (sweep.seed) manifest["seed"] = *sweep.seed;
  manifest["shard_cases"] = ids;
  WriteAtomic(o.out_dir + "/manifest.json", manifest.dump(2) + "\n");

  std::vector<ordered_json> rows(mine.size());
  std::atomic<int> done{0}, failed{0}, skipped{0};
  std::mutex progress_mutex;
  // Reference runs (no payload, no compensator) by their resolved spec: each is run once, by the
  // first worker that needs it; the others wait for its final tip z, its verdict and, after an
  // impulse, the damping ratio of its decay.
  std::mutex reference_mutex;
  std::map<std::string, std::shared_future<Reference>> references;
  auto reference = [&](const mjModel* m, const RunSpec& spec) {
    Scenario key_scenario;
    key_scenario.run = spec;
    const std::string key = fmt::format("{}\n{}", static_cast<const void*>(m), ScenarioYaml(key_scenario));
    std::promise<Reference> mine;
    std::shared_future<Reference> f;
    bool run_it = false;
    {
      std::lock_guard<std::mutex> lock(reference_mutex);
      auto it = references.find(key);
      if (it == references.end()) {
        f = references.emplace(key, mine.get_future().share()).first->second;
        run_it = true;
      } else {
        f = it->second;
      }
    }
    if (run_it) {
      try {
        const RunResult r = RunLockstep(m, spec, nullptr, "");
        Reference ref;
        ref.final_z = FinalTipZ(r);
        ref.verdict = r.verdict;
        ref.decay = ImpulseDecay(r, spec);
        mine.set_value(ref);
      } catch (const std::exception& e) {
        Reference ref;
        ref.verdict = metrics::Failed(metrics::Verdict::kFaulted, e.what());
        mine.set_value(ref);  // a reference that cannot run: the metrics are null
      }
    }
    return f.get();
  };
  // A case's own failure is its row's; a folder or file that cannot be written stops the batch
  // and keeps what is complete.
  try {
    ParallelFor(static_cast<int>(mine.size()), o.jobs, [&](int k, int) {
      const SweepCase& c = sweep.cases[mine[k]];
      const std::string dir = o.out_dir + "/" + c.id;
      const std::string yaml = ScenarioYaml(c.scenario);
      ordered_json row;
      const std::string summary_path = dir + "/summary.json";
      bool skip = false;
      if (fs::exists(summary_path)) {
        const auto old = ordered_json::parse(ReadAll(summary_path), nullptr, false);
        if (!old.is_discarded() && old.value("scenario_yaml", "") == yaml && old.contains("verdict")) {
          row = old;
          skip = true;
        }
      }
      if (!skip) {
        fs::create_directories(dir);
        WriteAtomic(dir + "/scenario.yaml", yaml);
        const auto& sc = c.scenario;
        const mjModel* m = models.at(model_key(sc)).get();
        const controller::DeflectionEstimator* e = nullptr;
        if (sc.run.controller.static_compensation) e = estimators.at(sc.Weights()).get();
        RunResult r;
        try {
          r = RunLockstep(m, sc.run, e, dir + "/run.csv");
        } catch (const std::exception& ex) {
          r.completed = false;
          r.failure = ex.what();
          r.verdict = metrics::Failed(metrics::Verdict::kFaulted, ex.what());
        }
        row["case"] = c.id;
        ordered_json varied;
        for (const auto& [key, value] : c.varied) varied[key] = value;
        row["varied"] = varied;
        FillRow(row, r, sc.run, reference(m, UnloadedReference(sc.run)),
                Compensated(sc.run) ? std::optional<Reference>(reference(m, UncompensatedReference(sc.run))) : std::nullopt);
        const std::string spec_failures = CheckSpec(sweep.spec, row);
        row["in_spec"] = spec_failures.empty();
        row["spec_failures"] = spec_failures.empty() ? ordered_json(nullptr) : ordered_json(spec_failures);
        row["scenario_yaml"] = yaml;
        WriteAtomic(summary_path, row.dump(2) + "\n");  // last: marks the case complete
      } else {
        ++skipped;
      }
      if (!row.value("ok", false)) ++failed;
      rows[k] = row;
      const int n = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        o.progress(n, failed, report.total);
      }
    });
  } catch (const IoError& e) {
    throw IoError(fmt::format("{}: the batch stopped: {}", o.out_dir, e.what()));
  }
  report.skipped = skipped;
  report.failed = failed;
  report.ran = report.total - report.skipped;
  for (auto& r : rows) {
    ordered_json shown = r;
    shown.erase("scenario_yaml");
    report.rows.push_back(shown);
  }
  report.statistics = WriteTables(sweep.name, report.rows, sweep.varied_keys, o.out_dir, report.summary_csv,
                                  report.summary_json, report.out_of_spec);
  return report;
}

MergeReport MergeBatches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  MergeReport m;
  std::map<std::string, ordered_json> rows;
  std::map<std::string, std::string> where;
  std::vector<std::string> keys;
  size_t total = 0;
  std::string sweep;
  ordered_json seed;  // the random block's seed, null without one: shards of other draws do not merge
  for (const auto& d : dirs) {
    const auto manifest = ordered_json::parse(ReadAll(d + "/manifest.json"), nullptr, false);
    if (manifest.is_discarded() || !manifest.is_object() || !manifest.contains("sweep") || !manifest.contains("cases") ||
        !manifest.contains("varied") || !manifest.contains("shard_cases")) {
      throw ModelError(fmt::format("{}: no readable manifest.json (not a batch folder)", d));
    }
    if (sweep.empty()) {
      sweep = manifest["sweep"].get<std::string>();
      total = manifest["cases"].get<size_t>();
      keys = manifest["varied"].get<std::vector<std::string>>();
      seed = manifest.value("seed", ordered_json(nullptr));
    } else if (manifest["sweep"] != sweep || manifest["cases"].get<size_t>() != total) {
      throw ModelError(fmt::format("{}: holds sweep '{}' ({} cases), not '{}' ({} cases)", d,
                                   manifest["sweep"].get<std::string>(), manifest["cases"].get<size_t>(), sweep, total));
    } else if (manifest.value("seed", ordered_json(nullptr)) != seed) {
      throw ModelError(fmt::format("{}: holds sweep '{}' drawn with seed {}, not {}", d, sweep,
                                   manifest.value("seed", ordered_json(nullptr)).dump(), seed.dump()));
    }
    for (const auto& id : manifest["shard_cases"]) {
      const std::string c = id.get<std::string>();
      const auto row = ordered_json::parse(ReadAll(d + "/" + c + "/summary.json"), nullptr, false);
      if (row.is_discarded()) continue;  // not complete: reported missing below
      if (rows.count(c)) {
        m.duplicates.push_back(fmt::format("{} (in {} and {})", c, where[c], d));
        continue;
      }
      ordered_json shown = row;
      shown.erase("scenario_yaml");
      rows[c] = shown;
      where[c] = d;
    }
  }
  for (size_t i = 0; i < total; ++i) {
    const std::string c = fmt::format("case-{:04d}", i);
    if (rows.count(c)) m.rows.push_back(rows[c]); else m.missing.push_back(c);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", out_dir, ec.message()));
  m.sweep = sweep;
  m.statistics = WriteTables(sweep, m.rows, keys, out_dir, m.summary_csv, m.summary_json, m.out_of_spec);
  return m;
}

}  // namespace crane::studies
