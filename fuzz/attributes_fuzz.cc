// libFuzzer target: one MJCF plugin attribute's text (a C string, as
// mj_getPluginConfig gives it) through the parsing Attributes uses
// (plugins::attribute::Number, List, Integer, Choice). The first byte picks
// the reader and its range, the rest is the text. Bad text must throw
// InputError; a value that is accepted lies in its range and is what the C
// library reads from the same text (strtod / strtol consume all of it).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "plugins/attributes.h"

namespace {

using namespace crane::plugins;

std::string Trimmed(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// The C library's reading of one number: all of it, or not a number.
bool Agrees(const std::string& item, double v) {
  const std::string t = Trimmed(item);
  char* end = nullptr;
  const double c = std::strtod(t.c_str(), &end);
  return !t.empty() && *end == '\0' && c == v;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t pick = data[0];
  const std::string buffer(reinterpret_cast<const char*>(data + 1), size - 1);
  const char* value = buffer.c_str();  // up to the first NUL, like MJCF's
  const auto raw = attribute::AttributeText(value);
  static const Range kRanges[] = {Positive("m"), NonNegative("bar", 400), {-1.0, 1.0, false, true, ""},
                                  {-1e300, 1e300}};
  const Range& range = kRanges[(pick >> 2) & 3];
  const std::string where = "plugin 'fuzz' instance 0";
  try {
    switch (pick & 3) {
      case 0: {
        const double v = attribute::Number(where, "key", raw, range, std::nullopt);
        if (!raw || !std::isfinite(v) || !Agrees(value, v)) __builtin_trap();
        if (v < range.lo || v > range.hi || (range.lo_open && v == range.lo) || (range.hi_open && v == range.hi)) {
          __builtin_trap();
        }
        break;
      }
      case 1: {
        const size_t n = 1 + ((pick >> 4) & 3);
        const auto v = attribute::List(where, "key", raw, n, range, std::nullopt);
        if (v.size() != n) __builtin_trap();
        for (double x : v)
          if (!std::isfinite(x) || x < range.lo || x > range.hi) __builtin_trap();
        break;
      }
      case 2: {
        const int v = attribute::Integer(where, "key", raw, -1000, 1000, std::nullopt);
        if (!raw || v < -1000 || v > 1000) __builtin_trap();
        const std::string t = Trimmed(value);
        char* end = nullptr;
        errno = 0;
        const long c = std::strtol(t.c_str(), &end, 10);
        if (t.empty() || *end != '\0' || errno != 0 || c != v) __builtin_trap();
        break;
      }
      default: {
        const std::string v = attribute::Choice(where, "key", raw, {"main", "knuckle", "telescope"});
        if (v != "main" && v != "knuckle" && v != "telescope") __builtin_trap();
        break;
      }
    }
  } catch (const crane::InputError& e) {
    if (std::strncmp(e.what(), where.c_str(), where.size()) != 0) __builtin_trap();  // message without its prefix
  }
  return 0;
}
