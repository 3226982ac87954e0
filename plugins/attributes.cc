#include "plugins/attributes.h"

#include <charconv>
#include <cmath>
#include <cctype>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace crane::plugins {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

bool Inside(const Range& r, double v) {
  const bool lo = r.lo_open ? v > r.lo : v >= r.lo;
  const bool hi = r.hi_open ? v < r.hi : v <= r.hi;
  return lo && hi;
}

std::string Describe(const Range& r) {
  auto num = [](double v) { return std::abs(v) >= 1e299 ? std::string("inf") : fmt::format("{:g}", v); };
  return fmt::format("{}{}, {}{}{}{}", r.lo_open ? "(" : "[", num(r.lo), num(r.hi), r.hi_open ? ")" : "]",
                     *r.unit ? " " : "", r.unit);
}

}  // namespace


namespace attribute {
namespace {
[[noreturn]] void Fail(const std::string& where, const std::string& message) {
  throw InputError(where + ": " + message);
}
}  // namespace

std::optional<std::string_view> AttributeText(const char* value) {
  if (value == nullptr || Trim(value).empty()) return std::nullopt;
  return std::string_view(value);
}

double Number(const std::string& where, const char* key, std::optional<std::string_view> raw, const Range& range,
              std::optional<double> fallback) {
  if (!raw) {
    if (fallback) return *fallback;
    Fail(where, fmt::format("missing required attribute '{}' (a number in {})", key, Describe(range)));
  }
  const auto v = ParseNumber(*raw);
  if (!v) Fail(where, fmt::format("attribute '{}' = '{}' is not a number", key, *raw));
  if (!Inside(range, *v)) Fail(where, fmt::format("attribute '{}' = '{}' is outside {}", key, *raw, Describe(range)));
  return *v;
}

double Checked(const std::string& where, const char* key, double value, const Range& range) {
  if (!std::isfinite(value) || !Inside(range, value)) {
    Fail(where, fmt::format("override of attribute '{}' = {} is outside {}", key, value, Describe(range)));
  }
  return value;
}

std::vector<double> List(const std::string& where, const char* key, std::optional<std::string_view> raw, size_t n,
                         const Range& range, std::optional<std::vector<double>> fallback) {
  if (!raw) {
    if (fallback) return *fallback;
    Fail(where, fmt::format("missing required attribute '{}' ({} numbers in {})", key, n, Describe(range)));
  }
  std::vector<double> out;
  std::string_view rest = Trim(*raw);
  while (!rest.empty()) {
    const size_t cut = rest.find_first_of(" \t\n\r");
    const std::string_view item = rest.substr(0, cut);
    const auto v = ParseNumber(item);
    if (!v) Fail(where, fmt::format("attribute '{}' = '{}': '{}' is not a number", key, *raw, item));
    if (!Inside(range, *v)) {
      Fail(where, fmt::format("attribute '{}' = '{}': {} is outside {}", key, *raw, item, Describe(range)));
    }
    out.push_back(*v);
    rest = cut == std::string_view::npos ? std::string_view() : Trim(rest.substr(cut));
  }
  if (out.size() != n)
    Fail(where, fmt::format("attribute '{}' = '{}' needs {} numbers, has {}", key, *raw, n, out.size()));
  return out;
}

int Integer(const std::string& where, const char* key, std::optional<std::string_view> raw, int lo, int hi,
            std::optional<int> fallback) {
  if (!raw) {
    if (fallback) return *fallback;
    Fail(where, fmt::format("missing required attribute '{}' (an integer in [{}, {}])", key, lo, hi));
  }
  const std::string_view t = Trim(*raw);
  int v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || end != t.data() + t.size())
    Fail(where, fmt::format("attribute '{}' = '{}' is not an integer", key, *raw));
  if (v < lo || v > hi) Fail(where, fmt::format("attribute '{}' = '{}' is outside [{}, {}]", key, *raw, lo, hi));
  return v;
}

std::string Choice(const std::string& where, const char* key, std::optional<std::string_view> raw,
                   const std::vector<std::string>& options) {
  const std::string list = fmt::format("'{}'", fmt::join(options, "', '"));
  if (!raw) Fail(where, fmt::format("missing required attribute '{}' (one of {})", key, list));
  const std::string v(Trim(*raw));
  for (const auto& o : options)
    if (v == o) return v;
  Fail(where, fmt::format("attribute '{}' = '{}' is not one of {}", key, *raw, list));
}

std::string Name(const std::string& where, const char* key, std::optional<std::string_view> raw) {
  if (!raw) Fail(where, fmt::format("missing required attribute '{}' (a name)", key));
  const std::string v(Trim(*raw));
  for (char c : v) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) {
      Fail(where, fmt::format("attribute '{}' = '{}' is not a name (letters, digits, '_')", key, *raw));
    }
  }
  return v;
}

}  // namespace attribute

std::string OverrideNumericName(const std::string& instance, const std::string& attribute) {
  return "override:" + instance + ":" + attribute;
}

Attributes::Attributes(const mjModel* m, int instance, std::string plugin) : m_(m), instance_(instance) {
  const char* name = m->name_pluginadr[instance] >= 0 ? m->names + m->name_pluginadr[instance] : "";
  name_ = name;
  where_ = *name ? fmt::format("plugin '{}' instance '{}'", plugin, name)
                 : fmt::format("plugin '{}' instance {}", plugin, instance);
}

void Attributes::Fail(const std::string& message) const { throw InputError(where_ + ": " + message); }

std::optional<std::string_view> Attributes::Raw(const char* key) const {
  return attribute::AttributeText(mj_getPluginConfig(m_, instance_, key));
}

std::optional<double> Attributes::Override(const char* key) const {
  if (name_.empty()) return std::nullopt;
  const int id = mj_name2id(m_, mjOBJ_NUMERIC, OverrideNumericName(name_, key).c_str());
  if (id < 0) return std::nullopt;
  if (m_->numeric_size[id] != 1) Fail(fmt::format("the override of attribute '{}' must be one number", key));
  return m_->numeric_data[m_->numeric_adr[id]];
}

double Attributes::Number(const char* key, const Range& range, std::optional<double> fallback) const {
  if (const auto v = Override(key)) return attribute::Checked(where_, key, *v, range);
  return attribute::Number(where_, key, Raw(key), range, fallback);
}

std::vector<double> Attributes::List(const char* key, size_t n, const Range& range,
                                     std::optional<std::vector<double>> fallback) const {
  if (Override(key)) Fail(fmt::format("attribute '{}' is {} numbers: one number cannot override it", key, n));
  return attribute::List(where_, key, Raw(key), n, range, std::move(fallback));
}

int Attributes::Integer(const char* key, int lo, int hi, std::optional<int> fallback) const {
  return attribute::Integer(where_, key, Raw(key), lo, hi, fallback);
}

std::string Attributes::Choice(const char* key, const std::vector<std::string>& options) const {
  return attribute::Choice(where_, key, Raw(key), options);
}

std::string Attributes::Name(const char* key) const { return attribute::Name(where_, key, Raw(key)); }

}  // namespace crane::plugins
