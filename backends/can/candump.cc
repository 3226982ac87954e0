// candump's log format: writing a frame (and the note on why it was
// rejected or ignored) and reading one back, strictly (docs/can.md).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <fmt/format.h>
#include <string_view>

#include "backends/can/codec.h"
#include "core/number.h"

namespace crane::can {

std::string CandumpLine(double time, const std::string& iface, const Frame& f) {
  const int n = std::min<int>(f.len, 8);  // never past the 8 data bytes
  std::string data;
  for (int i = 0; i < n; ++i) data += fmt::format("{:02X}", f.data[i]);
  const std::string stamp = fmt::format("({:.6f}) {}", time, iface);
  switch (f.kind) {
    case Kind::kMalformed:
      return fmt::format("# {} malformed: {}; id {:08X}, length field {}, data {}", stamp, DescribeMalformed(f), f.id,
                         f.dlc, data.empty() ? "none" : data);
    case Kind::kError:
      return fmt::format("{} {:08X}#{}", stamp, kErrFlag | (f.id & 0x1FFFFFFF), data);
    case Kind::kRemote: {
      const std::string rtr = f.len > 0 && f.len <= 8 ? fmt::format("R{}", f.len) : "R";
      return f.extended ? fmt::format("{} {:08X}#{}", stamp, f.id & 0x1FFFFFFF, rtr)
                        : fmt::format("{} {:03X}#{}", stamp, f.id & 0x7FF, rtr);
    }
    case Kind::kData: break;
  }
  return f.extended ? fmt::format("{} {:08X}#{}", stamp, f.id & 0x1FFFFFFF, data)
                    : fmt::format("{} {:03X}#{}", stamp, f.id & 0x7FF, data);
}

std::string CandumpRecord(const std::string& iface, const FrameRecord& r) {
  std::string line = CandumpLine(r.time, iface, r.frame);
  switch (r.note) {
    case LogNote::kNone: break;
    case LogNote::kIgnored: line += fmt::format("\n# ignored: {}", ToString(r.error)); break;
    case LogNote::kIgnoredErrorFrame: line += "\n# ignored: error frame: " + DescribeErrorFrame(r.frame); break;
    case LogNote::kRejectedErrorFrame: line += "\n# rejected: error frame: " + DescribeErrorFrame(r.frame); break;
    case LogNote::kRejected: line += fmt::format("\n# rejected: {}", ToString(r.error)); break;
    case LogNote::kNotRead: line += "\n# not read: the cycle's bound"; break;
  }
  return line;
}

}  // namespace crane::can

namespace crane::can {

namespace {
bool AllOf(const std::string& s, int (*pred)(int)) {
  for (const char c : s)
    if (!pred(static_cast<unsigned char>(c))) return false;
  return true;
}
// The whole number in [0, 999] between `prefix` (where `text` starts) and the next `suffix`, read by
// the project's number reader (core/number.h); -1 if there is none.
int Between(const std::string& text, std::string_view prefix, std::string_view suffix) {
  if (text.rfind(prefix, 0) != 0) return -1;
  const size_t end = text.find(suffix, prefix.size());
  if (end == std::string::npos) return -1;
  const auto v = ParseNumber(std::string_view(text).substr(prefix.size(), end - prefix.size()));
  return v && *v >= 0 && *v <= 999 && *v == std::floor(*v) ? static_cast<int>(*v) : -1;
}

int Hex(char c) { return c <= '9' ? c - '0' : (c | 0x20) - 'a' + 10; }  // c already checked by isxdigit
}  // namespace

bool IsCandumpComment(const std::string& line) { return !line.empty() && line[0] == '#' && line.rfind("# (", 0) != 0; }

bool ParseCandumpLine(const std::string& line, double& time, std::string& iface, Frame& f, std::string& why) {
  int64_t us = 0;
  const bool ok = ParseCandumpLine(line, us, iface, f, why);
  time = static_cast<double>(us) * 1e-6;
  return ok;
}

bool ParseCandumpLine(const std::string& line, int64_t& time_us, std::string& iface, Frame& f, std::string& why) {
  // "(1700000000.123456) can0 0CFE3027#0102030405060708"
  f = Frame{};
  const bool malformed = line.rfind("# (", 0) == 0;  // "# (time) iface malformed: ..."
  const std::string text = malformed ? line.substr(2) : line;
  if (text.size() < 4 || text[0] != '(') return why = "expected '(' and a timestamp", false;
  const size_t close = text.find(')');
  if (close == std::string::npos) return why = "no ')' after the timestamp", false;
  const std::string stamp = text.substr(1, close - 1);
  const size_t dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0 || dot > 12 || stamp.size() - dot - 1 < 1 || stamp.size() - dot - 1 > 9 ||
      !AllOf(stamp.substr(0, dot), isdigit) || !AllOf(stamp.substr(dot + 1), isdigit)) {
    return why = "'" + stamp.substr(0, 40) + "' is not a timestamp (seconds.fraction, digits only)", false;
  }
  // Integer microseconds: 12 digits of seconds are at most 1e18 us, inside int64; a double would
  // resolve only about 1e-4 s there. A digit below the microsecond is refused, not rounded away.
  const std::string fraction = stamp.substr(dot + 1);
  if (fraction.size() > 6 && !AllOf(fraction.substr(6), [](int c) -> int { return c == '0'; })) {
    return why = "'" + stamp + "' is finer than a microsecond (candump's resolution)", false;
  }
  int64_t us = 0;
  for (size_t i = 0; i < dot; ++i) us = us * 10 + (stamp[i] - '0');
  for (size_t i = 0; i < 6; ++i) us = us * 10 + (i < fraction.size() ? fraction[i] - '0' : 0);
  time_us = us;
  if (close + 1 >= text.size() || text[close + 1] != ' ') return why = "expected ' ' after the timestamp", false;
  const size_t sp1 = text.find(' ', close + 2);
  if (sp1 == std::string::npos || sp1 == close + 2) return why = "expected an interface and a frame", false;
  iface = text.substr(close + 2, sp1 - close - 2);
  const std::string frame = text.substr(sp1 + 1);
  if (malformed) {
    if (frame.rfind("malformed:", 0) != 0) return why = "a '# (' comment that is not a malformed frame's", false;
    // Read back the reason DescribeMalformed wrote, so a replay names the same fault.
    f.kind = Kind::kMalformed;
    const int read = Between(frame, "malformed: a ", "-byte read");
    const int dlc = Between(frame, "malformed: length field ", " exceeds 8");
    if (read >= 0 && read < 16) {
      f.received = static_cast<uint8_t>(read);
    } else if (frame.rfind("malformed: a read longer than 16 bytes", 0) == 0) {
      f.received = 17;
    } else if (dlc > 8 && dlc <= 255) {
      f.dlc = static_cast<uint8_t>(dlc);
    } else {
      return why = "a malformed frame's comment without its reason", false;
    }
    return true;
  }
  if (frame.find_first_of(" \t\r") != std::string::npos) return why = "unexpected text after the frame", false;
  const size_t hash = frame.find('#');
  if (hash == std::string::npos) return why = "expected ID#DATA", false;
  const std::string id = frame.substr(0, hash);
  if ((id.size() != 3 && id.size() != 8) || !AllOf(id, isxdigit)) {
    return why = "'" + id.substr(0, 20) + "' is not an identifier (3 or 8 hexadecimal digits)", false;
  }
  uint32_t v = 0;
  for (const char c : id) v = (v << 4) | static_cast<uint32_t>(Hex(c));
  f.extended = id.size() == 8;
  if (!f.extended && v > 0x7FF) return why = "standard identifier '" + id + "' exceeds 7FF", false;
  if (f.extended && (v & kErrFlag)) {
    f.kind = Kind::kError;
    v &= ~kErrFlag;
  }
  if (v > 0x1FFFFFFF) return why = "identifier '" + id + "' exceeds 29 bits", false;
  f.id = v;
  const std::string data = frame.substr(hash + 1);
  if (!data.empty() && data[0] == 'R' && f.kind == Kind::kData) {
    f.kind = Kind::kRemote;
    if (data.size() == 1) return true;
    if (data.size() != 2 || data[1] < '0' || data[1] > '8')
      return why = "remote frame '" + data.substr(0, 20) + "': expected R or R0-R8", false;
    f.len = static_cast<uint8_t>(data[1] - '0');
    return true;
  }
  if (data.size() % 2 || data.size() > 16) return why = "data must be 0-8 bytes in hexadecimal", false;
  if (!AllOf(data, isxdigit)) return why = "'" + data + "' is not hexadecimal data", false;
  f.len = static_cast<uint8_t>(data.size() / 2);
  for (int i = 0; i < f.len; ++i) f.data[i] = static_cast<uint8_t>(Hex(data[2 * i]) << 4 | Hex(data[2 * i + 1]));
  return true;
}

}  // namespace crane::can
