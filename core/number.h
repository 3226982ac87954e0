// The project's one strict number reader: CLI options, plugin attributes,
// campaign CSVs, scenario and sweep files and the Slurm variables all read
// numbers through it.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>

namespace crane {

// All of `text` (surrounding white space aside) as one finite decimal
// number, else empty: no "4.0abc", no "inf" or "nan", no hex, no "+-5".
inline std::optional<double> ParseNumber(std::string_view text) {
  constexpr std::string_view space = " \t\r\n\v\f";
  const auto first = text.find_first_not_of(space);
  if (first == std::string_view::npos) return std::nullopt;
  text = text.substr(first, text.find_last_not_of(space) - first + 1);
  if (text.empty()) return std::nullopt;
  if (text.front() == '+') {
    text.remove_prefix(1);
    if (!text.empty() && text.front() == '-') return std::nullopt;  // from_chars alone would take "-5" of "+-5"
  }
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// All of `text` (surrounding white space aside) as one whole number in decimal
// digits, an optional '-' before them, else empty: no "1e3", "3.0", "0x10",
// "12abc" or a value beyond long long. For counts and indices (SLURM's).
inline std::optional<long long> ParseInteger(std::string_view text) {
  constexpr std::string_view space = " \t\r\n\v\f";
  const auto first = text.find_first_not_of(space);
  if (first == std::string_view::npos) return std::nullopt;
  text = text.substr(first, text.find_last_not_of(space) - first + 1);
  long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

// Digits only (no sign, no space), the whole of `text`, as an unsigned 64-bit
// number, else empty (beyond 2^64 - 1 too): a seed, a count.
inline std::optional<unsigned long long> ParseUnsigned(std::string_view text) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos) return std::nullopt;
  unsigned long long v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v, 10);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

}  // namespace crane
