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

// What a transport received (docs/can.md, "Frames that are not ours"):
// a data frame, a remote (RTR) frame, an error frame the CAN controller
// generated (bus-off, controller and protocol problems ...), or something
// that is no CAN frame at all (a short read, a length field above 8).
enum class Kind : uint8_t { kData, kRemote, kError, kMalformed };

struct Frame {
  uint32_t id = 0;   // data, remote: the identifier (29-bit, or 11-bit if !extended; no flag bits);
                     // error: the error classes (kErr* bits below)
  uint8_t len = 0;   // data bytes in `data`: always 0-8; remote: the requested length
  std::array<uint8_t, 8> data{};
  Kind kind = Kind::kData;
  bool extended = true;   // 29-bit identifier
  uint8_t dlc = 0;        // malformed: the length field as received (above 8 if that was the fault)
  uint8_t received = 16;  // malformed: bytes received (a whole struct can_frame is 16; 17: more)
};

// Error classes of an error frame's identifier (the values of linux/can/error.h).
inline constexpr uint32_t kErrTxTimeout = 0x001, kErrLostArbitration = 0x002, kErrController = 0x004,
                          kErrProtocol = 0x008, kErrTransceiver = 0x010, kErrAck = 0x020, kErrBusOff = 0x040,
                          kErrBusError = 0x080, kErrRestarted = 0x100, kErrCounters = 0x200;
inline constexpr uint32_t kErrFlag = 0x20000000;  // candump's and SocketCAN's error-frame flag
// "bus-off", "controller problem (RX error passive)", ... naming every class set and its details.
std::string DescribeErrorFrame(const Frame& f);
// Why a kMalformed frame is malformed: "length field 15 exceeds 8", "a 5-byte read, not 16".
std::string DescribeMalformed(const Frame& f);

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

// kForeign: a remote frame or a standard-identifier frame (ours are all
// extended data frames); kErrorFrame: an error frame; kMalformed: no CAN frame.
enum class Error { kNone, kLength, kUnknownId, kChecksum, kCounter, kRange, kForeign, kErrorFrame, kMalformed };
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
  std::array<long, 9> counts_{};
};

// candump's log line for a frame at `time` [s] on `iface`: "(1700000000.123456) can0 0CFE3027#0102...";
// a standard identifier in 3 digits ("123#..."), a remote frame "ID#R" (or "#R<len>"), an error
// frame with the error flag in its identifier ("20000040#<8 bytes>"). Never more than 8 data bytes.
// A malformed frame has no candump notation: it is a comment line,
// "# (time) iface malformed: <why>; id ... length field ... data ...", which crane replay reads back.
std::string CandumpLine(double time, const std::string& iface, const Frame& f);

// What a receiver made of a frame, for the log: the comment line after it.
enum class LogNote : uint8_t { kNone, kIgnored, kIgnoredErrorFrame, kRejectedErrorFrame, kRejected, kNotRead };
// One frame sent or received, as the 100 Hz loop hands it to a log: plain
// data (no allocation), formatted later by CandumpRecord.
struct FrameRecord {
  double time = 0.0;  // controller time [s]
  Frame frame;
  LogNote note = LogNote::kNone;
  Error error = Error::kNone;  // with kIgnored / kRejected
};
// The record's candump line, and its comment line ("# rejected: checksum mismatch") when it has a note.
std::string CandumpRecord(const std::string& iface, const FrameRecord& r);

}  // namespace crane::can

namespace crane::can {
// Parses one candump log line (as CandumpLine writes them, CR or LF already
// stripped); false (with `why`) if it is not one. Strict on hostile text: the
// timestamp is digits '.' digits (at most 12 and 9), the identifier 3 hex
// digits (standard, <= 7FF) or 8 (extended, <= 1FFFFFFF, or an error frame
// with the error flag), data 0-8 bytes in hex pairs (or "R" / "R<len>").
// A "# (time) iface malformed: ..." comment gives a kMalformed frame; other
// '#' lines are comments the caller skips (IsCandumpComment).
bool IsCandumpComment(const std::string& line);
// The timestamp in integer microseconds (digits below the microsecond must be 0).
bool ParseCandumpLine(const std::string& line, int64_t& time_us, std::string& iface, Frame& f, std::string& why);
// The same with the time in seconds (a double: exact to the microsecond below about 1e9 s).
bool ParseCandumpLine(const std::string& line, double& time, std::string& iface, Frame& f, std::string& why);
}  // namespace crane::can
