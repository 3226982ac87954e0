// libFuzzer target: one candump log line (what `crane replay` reads) into
// can::ParseCandumpLine. A line is accepted or rejected with a reason; an
// accepted frame has at most 8 bytes, zeros past its length, and writing it
// back with CandumpLine and reading that again gives the same frame and
// interface. Timestamps are not checked here (finiteness is the parser's
// business and may change).
#include <cstddef>
#include <cstdint>
#include <string>

#include "backends/can/codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crane::can;
  const std::string line(reinterpret_cast<const char*>(data), size);
  double time = 0;
  std::string iface, why;
  Frame f;
  f.len = 0xEE;
  f.data.fill(0xEE);
  if (!ParseCandumpLine(line, time, iface, f, why)) {
    if (why.empty()) __builtin_trap();  // rejected without a reason
    return 0;
  }
  if (f.len > 8) __builtin_trap();
  for (int i = f.len; i < 8; ++i)
    if (f.data[i] != 0) __builtin_trap();  // stale bytes past the length
  double time2 = 0;
  std::string iface2, why2;
  Frame g;
  if (!ParseCandumpLine(CandumpLine(time, iface, f), time2, iface2, g, why2)) __builtin_trap();
  if (g.id != f.id || g.len != f.len || g.data != f.data || iface2 != iface) __builtin_trap();
  return 0;
}
