#include "scenario/sweep_random.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include "core/number.h"
#include "core/random.h"

namespace crane::scenario::sweep_detail {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key,
                       const std::string& what) {
  throw InputError::At(file, LineOf(at), key, what);
}

std::string NodeText(const YAML::Node& v) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::Flow << v;
  return e.c_str();
}

namespace {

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

// Draw r of a random key, the double the case runs (no text between). Uniform: a + (b - a) u with u = Unit53(word 0),
// in [a, b]. Normal: Box-Muller, mean + sd sqrt(-2 ln u1) cos(2 pi u2) with u1 = 1 - Unit53(word 0) in (0, 1] and u2 =
// Unit53(word 1); std::log, std::cos and std::sqrt are the only library functions (not the standard library's
// distributions, whose algorithms differ between implementations).
}  // namespace

double Draw(const RandomKey& k, uint64_t seed, uint64_t r) {
  if (k.kind == "integer") {  // a + floor((b - a + 1) u): each whole number of [a, b] alike (a seed, say)
    const double n = k.b - k.a + 1.0;
    return std::min(k.b, k.a + std::floor(n * Unit53(Word(seed, k.key, r, 0))));
  }
  if (k.kind == "uniform") return std::clamp(k.a + (k.b - k.a) * Unit53(Word(seed, k.key, r, 0)), k.a, k.b);
  const double u1 = 1.0 - Unit53(Word(seed, k.key, r, 0)), u2 = Unit53(Word(seed, k.key, r, 1));
  return k.a + k.b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace {

// The keys of one mapping KEY -> {distribution: [x, y]}, appended to b; `file` for messages.
void ParseRandomKeys(const std::string& file, const YAML::Node& keys, const std::string& at_keys, RandomBlock& b) {
  if (!keys.IsMap() || keys.size() == 0)
    Fail(file, keys, at_keys.empty() ? "(top level)" : at_keys,
         "expected a mapping of key path -> {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}");
  for (const auto& kv : keys) {
    if (!kv.first.IsScalar())
      Fail(file, kv.first, at_keys.empty() ? "(top level)" : at_keys, "a key must be a scenario key path");
    RandomKey rk;
    rk.key = kv.first.as<std::string>();
    const std::string at = at_keys.empty() ? rk.key : at_keys + "." + rk.key;
    for (size_t i = 0; i < b.keys.size(); ++i) {
      if (b.keys[i].key == rk.key)
        Fail(file, kv.first, at, fmt::format("drawn twice (also {}:{})", b.files[i], LineOf(b.marks[i])));
    }
    const YAML::Node& d = kv.second;
    if (!d.IsMap() || d.size() != 1 || !d.begin()->first.IsScalar()) {
      Fail(file, d.IsDefined() ? d : kv.first, at,
           "expected {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}");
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
      const auto parsed = v[i].IsScalar() ? ParseNumber(v[i].Scalar()) : std::nullopt;  // core/number.h
      if (!parsed) Fail(file, v[i], at + "." + rk.kind, fmt::format("expected a number, found '{}'", NodeText(v[i])));
      x[i] = *parsed;
    }
    rk.a = x[0];
    rk.b = x[1];
    if (rk.kind == "uniform" && !(rk.a < rk.b))
      Fail(file, v, at + ".uniform", fmt::format("needs a < b, found [{}, {}]", rk.a, rk.b));
    if (rk.kind == "normal" && !(rk.b >= 0))
      Fail(file, v, at + ".normal", fmt::format("needs sd >= 0, found {}", rk.b));
    if (rk.kind == "integer" && !(rk.a == std::floor(rk.a) && rk.b == std::floor(rk.b) && rk.a <= rk.b && rk.a >= 0 &&
                                  rk.b <= 9007199254740992.0)) {
      Fail(file, v, at + ".integer",
           fmt::format("needs whole numbers 0 <= a <= b <= 2^53, found [{}, {}]", rk.a, rk.b));
    }
    b.keys.push_back(rk);
    b.marks.push_back(kv.first);
    b.files.push_back(file);
  }
}

}  // namespace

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
    const auto parsed = ParseUnsigned(t);  // core/number.h: a seed takes all 64 bits
    if (!parsed) {
      Fail(file, v, std::string("random.") + k,
           fmt::format("expected {}, found '{}'", what, v.IsScalar() ? t : NodeText(v)));
    }
    return static_cast<uint64_t>(*parsed);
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
      throw InputError(fmt::format("{}:{}: not valid YAML: {}", set, std::max(1, e.mark.line + 1), e.msg),
                       "random.keys_from");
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
    if (!known.empty())
      throw InputError(
          fmt::format("{}: --only {}: not a random key of this sweep (its keys: {})", path, o.only, known));
  }
  if (o.count) b.count = o.count;
}

}  // namespace crane::scenario::sweep_detail
