// The crane bus's frames (crane.dbc, docs/can.md): encoding and decoding
// through the C code cantools generates from the DBC at build time, plus the
// end-to-end protection (4-bit rolling counter, CRC-8 SAE J1850 over bytes
// 0-6 and the PGN's low byte) and the checks a receiver makes before it
// trusts a frame. No Linux CAN headers: a Frame is what a transport carries.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace crane::can {

struct Frame {
  uint32_t id = 0;   // 29-bit identifier (no flag bits)
  uint8_t len = 0;   // data length [bytes]
  std::array<uint8_t, 8> data{};
};

// Identifiers (priority 3, PGN, source address).
inline constexpr uint32_t kValveCommand[3] = {0x0CFE3027, 0x0CFE3127, 0x0CFE3227};  // main, knuckle, telescope
inline constexpr uint32_t kHeartbeat = 0x0CFF2027;
inline constexpr uint32_t kPositions = 0x0CFF1013;
inline constexpr uint32_t kPressuresMainKnuckle = 0x0CFF1113;
inline constexpr uint32_t kPressuresTelescope = 0x0CFF1213;
inline constexpr uint32_t kEcuStatus = 0x0CFF1313;
inline constexpr int kBitRate = 500000;  // [bit/s]

// CRC-8 SAE J1850 (poly 0x1D, init 0xFF, final xor 0xFF) over data[0..6] then data_id.
uint8_t Checksum(const uint8_t* data, uint8_t data_id);

// Init: configured, not driving (valves neutral); Stopping: the controller is
// ending (valves neutral, the ECU may end too).
enum class Controller : uint8_t { kInit = 0, kRunning = 1, kFault = 2, kStopping = 3 };
enum class Ecu : uint8_t { kInit = 0, kReady = 1, kFault = 2 };

// Physical values of every message, SI except where the DBC (and the
// paper's interface) uses bar.
struct Signals {
  double valve[3] = {0, 0, 0};       // [-1, 1]
  Controller controller = Controller::kInit;
  double x_main = 0, x_knuckle = 0, x_telescope = 0;  // [m]
  double p_a[3] = {0, 0, 0}, p_b[3] = {0, 0, 0};      // [Pa]
  Ecu ecu = Ecu::kInit;
  uint8_t fault_code = 0;
  // The control cycle (mod 65536) a heartbeat's commands and an EcuStatus's
  // sensor set belong to: what lets the synchronous mode pair them up.
  uint16_t controller_cycle = 0, ecu_cycle = 0;
};

// The sender's side: one rolling counter per message.
class Encoder {
 public:
  Frame ValveCommand(int valve, double u);  // u clamped to [-1, 1]
  Frame Heartbeat(Controller state, uint16_t cycle = 0);
  Frame Positions(double x_main, double x_knuckle, double x_telescope);
  Frame PressuresMainKnuckle(double pa_main, double pb_main, double pa_knuckle, double pb_knuckle);
  Frame PressuresTelescope(double pa, double pb);
  Frame EcuStatus(Ecu state, uint8_t fault_code, uint16_t cycle = 0);

 private:
  Frame Seal(uint32_t id, const uint8_t* packed);
  std::array<uint8_t, 8> counters_{};
};

enum class Error { kNone, kLength, kUnknownId, kChecksum, kCounter, kRange };
const char* ToString(Error e);

// The receiver's side: a frame is used only if its length, identifier,
// checksum, counter (exactly one more than the last of that message) and
// values (the DBC's ranges) are right; every rejection is counted.
class Decoder {
 public:
  Error Decode(const Frame& f, Signals& out);
  long count(Error e) const { return counts_[static_cast<int>(e)]; }
  long rejected() const;
  // Forget the counters' history (after a reset, or a bus pause).
  void Resync() { seen_.fill(false); }

 private:
  int Slot(uint32_t id) const;
  std::array<uint8_t, 8> last_{};
  std::array<bool, 8> seen_{};
  std::array<long, 6> counts_{};
};

// candump's log line for a frame at `time` [s] on `iface`: "(1700000000.123456) can0 0CFE3027#0102...".
std::string CandumpLine(double time, const std::string& iface, const Frame& f);

}  // namespace crane::can

namespace crane::can {
// Parses one candump log line; false (with `why`) if it is not one.
bool ParseCandumpLine(const std::string& line, double& time, std::string& iface, Frame& f, std::string& why);
}  // namespace crane::can
