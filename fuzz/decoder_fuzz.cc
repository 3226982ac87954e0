// libFuzzer target: arbitrary bytes as a stream of CAN frames into one
// Decoder (identifier, length and data from the input), so counters and
// every message's unpacking see hostile input. Built with clang
// -fsanitize=fuzzer,address,undefined (fuzz/CMakeLists.txt, target
// can_decoder_fuzz).
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "backends/can/codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace crane::can;
  static constexpr uint32_t kIds[] = {kValveCommand[0], kValveCommand[1], kValveCommand[2], kHeartbeat,
                                      kPositions,       kPressuresMainKnuckle, kPressuresTelescope, kEcuStatus};
  Decoder d;
  Signals s;
  while (size >= 2) {
    Frame f;
    // One byte picks a known identifier (or a raw one when its top bit is set), one the length.
    const uint8_t pick = data[0], len = data[1];
    data += 2, size -= 2;
    if (pick & 0x80) {
      uint32_t raw = 0;
      std::memcpy(&raw, data, size >= 4 ? 4 : size);
      f.id = raw & 0x1FFFFFFF;
    } else {
      f.id = kIds[pick % 8];
    }
    f.len = len % 16;  // lengths past 8 too: a malformed frame must be rejected, not read past
    const size_t n = size < 8 ? size : 8;
    std::memcpy(f.data.data(), data, n);
    data += n, size -= n;
    const Error e = d.Decode(f, s);
    if (e == Error::kNone && f.len != 8) __builtin_trap();  // accepted a wrong length
    if (e == Error::kNone && !(s.valve[0] >= -1.0 && s.valve[0] <= 1.0)) __builtin_trap();
  }
  return 0;
}
