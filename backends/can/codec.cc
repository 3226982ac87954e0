#include "backends/can/codec.h"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>

extern "C" {
#include "crane_can.h"
}

namespace crane::can {
namespace {

constexpr uint32_t kIds[8] = {kValveCommand[0], kValveCommand[1], kValveCommand[2], kHeartbeat,
                              kPositions,       kPressuresMainKnuckle, kPressuresTelescope, kEcuStatus};

uint8_t DataId(uint32_t id) { return static_cast<uint8_t>((id >> 8) & 0xFF); }  // the PGN's low byte

double Bar(double pa) { return pa * 1e-5; }

// cantools' generated encode truncates toward zero; the nearest raw value is
// that or its neighbour, whichever decodes closer (the DBC stays the only
// place the scales live).
template <class Raw, class Enc, class Dec>
Raw Nearest(double v, Enc encode, Dec decode) {
  const Raw r = encode(v);
  Raw best = r;
  for (int d : {-1, 1}) {
    const Raw c = static_cast<Raw>(r + d);
    if ((d > 0 && c < r) || (d < 0 && c > r)) continue;  // no wrap-around
    if (std::abs(decode(c) - v) < std::abs(decode(best) - v)) best = c;
  }
  return best;
}
#define CRANE_NEAREST(type, name, v) Nearest<type>(v, name##_encode, name##_decode)
double Pa(double bar) { return bar * 1e5; }

}  // namespace

uint8_t Checksum(const uint8_t* data, uint8_t data_id) {
  uint8_t crc = 0xFF;
  auto feed = [&](uint8_t byte) {
    crc ^= byte;
    for (int b = 0; b < 8; ++b)
      crc = (crc & 0x80) ? static_cast<uint8_t>((crc << 1) ^ 0x1D) : static_cast<uint8_t>(crc << 1);
  };
  for (int i = 0; i < 7; ++i) feed(data[i]);
  feed(data_id);
  return crc ^ 0xFF;
}

Frame Encoder::Seal(uint32_t id, const uint8_t* packed) {
  Frame f;
  f.id = id;
  f.len = 8;
  std::copy(packed, packed + 8, f.data.begin());
  int slot = 0;
  while (kIds[slot] != id) ++slot;
  const uint8_t counter = counters_[slot];
  counters_[slot] = (counter + 1) & 0x0F;
  f.data[6] = static_cast<uint8_t>((f.data[6] & 0xF0) | counter);  // Counter: bits 48-51
  f.data[7] = Checksum(f.data.data(), DataId(id));                 // Checksum: bits 56-63
  return f;
}

Frame Encoder::ValveCommand(int valve, double u) {
  u = std::isfinite(u) ? std::clamp(u, -1.0, 1.0) : 0.0;
  uint8_t buf[8] = {};
  switch (valve) {
    case 0: {
      crane_can_valve_command_main_t m{};
      m.flow_command = CRANE_NEAREST(int16_t, crane_can_valve_command_main_flow_command, u);
      crane_can_valve_command_main_pack(buf, &m, sizeof buf);
      break;
    }
    case 1: {
      crane_can_valve_command_knuckle_t m{};
      m.flow_command = CRANE_NEAREST(int16_t, crane_can_valve_command_knuckle_flow_command, u);
      crane_can_valve_command_knuckle_pack(buf, &m, sizeof buf);
      break;
    }
    default: {
      crane_can_valve_command_telescope_t m{};
      m.flow_command = CRANE_NEAREST(int16_t, crane_can_valve_command_telescope_flow_command, u);
      crane_can_valve_command_telescope_pack(buf, &m, sizeof buf);
      valve = 2;
    }
  }
  return Seal(kValveCommand[valve], buf);
}

Frame Encoder::Heartbeat(Controller state, uint16_t cycle) {
  crane_can_controller_heartbeat_t m{};
  m.state = static_cast<uint8_t>(state);
  m.cycle = cycle;
  uint8_t buf[8] = {};
  crane_can_controller_heartbeat_pack(buf, &m, sizeof buf);
  return Seal(kHeartbeat, buf);
}

Frame Encoder::Positions(double xm, double xk, double xt) {
  crane_can_cylinder_positions_t m{};
  m.x_main = CRANE_NEAREST(uint16_t, crane_can_cylinder_positions_x_main, std::clamp(xm, 0.0, 1.3107));
  m.x_knuckle = CRANE_NEAREST(uint16_t, crane_can_cylinder_positions_x_knuckle, std::clamp(xk, 0.0, 1.3107));
  m.x_telescope = CRANE_NEAREST(uint16_t, crane_can_cylinder_positions_x_telescope, std::clamp(xt, 0.0, 13.107));
  uint8_t buf[8] = {};
  crane_can_cylinder_positions_pack(buf, &m, sizeof buf);
  return Seal(kPositions, buf);
}

Frame Encoder::PressuresMainKnuckle(double pa_m, double pb_m, double pa_k, double pb_k) {
  auto b = [](double pa) { return std::clamp(Bar(pa), -1.0, 408.5); };
  crane_can_pressures_main_knuckle_t m{};
  m.pa_main = CRANE_NEAREST(uint16_t, crane_can_pressures_main_knuckle_pa_main, b(pa_m));
  m.pb_main = CRANE_NEAREST(uint16_t, crane_can_pressures_main_knuckle_pb_main, b(pb_m));
  m.pa_knuckle = CRANE_NEAREST(uint16_t, crane_can_pressures_main_knuckle_pa_knuckle, b(pa_k));
  m.pb_knuckle = CRANE_NEAREST(uint16_t, crane_can_pressures_main_knuckle_pb_knuckle, b(pb_k));
  uint8_t buf[8] = {};
  crane_can_pressures_main_knuckle_pack(buf, &m, sizeof buf);
  return Seal(kPressuresMainKnuckle, buf);
}

Frame Encoder::PressuresTelescope(double pa, double pb) {
  auto b = [](double p) { return std::clamp(Bar(p), -1.0, 654.35); };
  crane_can_pressures_telescope_t m{};
  m.pa_telescope = CRANE_NEAREST(uint16_t, crane_can_pressures_telescope_pa_telescope, b(pa));
  m.pb_telescope = CRANE_NEAREST(uint16_t, crane_can_pressures_telescope_pb_telescope, b(pb));
  uint8_t buf[8] = {};
  crane_can_pressures_telescope_pack(buf, &m, sizeof buf);
  return Seal(kPressuresTelescope, buf);
}

Frame Encoder::EcuStatus(Ecu state, uint8_t fault_code, uint16_t cycle) {
  crane_can_ecu_status_t m{};
  m.state = static_cast<uint8_t>(state);
  m.fault_code = fault_code;
  m.cycle = cycle;
  uint8_t buf[8] = {};
  crane_can_ecu_status_pack(buf, &m, sizeof buf);
  return Seal(kEcuStatus, buf);
}

const char* ToString(Error e) {
  switch (e) {
    case Error::kNone: return "ok";
    case Error::kLength: return "wrong length";
    case Error::kUnknownId: return "unknown identifier";
    case Error::kChecksum: return "checksum mismatch";
    case Error::kCounter: return "counter jump";
    case Error::kRange: return "value out of range";
    case Error::kForeign: return "not an extended data frame (remote or standard identifier)";
    case Error::kErrorFrame: return "error frame";
    case Error::kMalformed: return "malformed";
  }
  return "?";
}

int Decoder::Slot(uint32_t id) const {
  for (int i = 0; i < 8; ++i)
    if (kIds[i] == id) return i;
  return -1;
}

long Decoder::rejected() const {
  long n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i];
  return n;
}

Error Decoder::Decode(const Frame& f, Signals& out) {
  auto reject = [&](Error e) {
    ++counts_[static_cast<int>(e)];
    return e;
  };
  if (f.kind == Kind::kError) return reject(Error::kErrorFrame);
  if (f.kind == Kind::kMalformed) return reject(Error::kMalformed);
  if (f.kind != Kind::kData || !f.extended) return reject(Error::kForeign);
  const int slot = Slot(f.id);
  if (slot < 0) return reject(Error::kUnknownId);
  if (f.len != 8) return reject(Error::kLength);
  if (Checksum(f.data.data(), DataId(f.id)) != f.data[7]) return reject(Error::kChecksum);
  const uint8_t counter = f.data[6] & 0x0F;
  if (seen_[slot] && counter != ((last_[slot] + 1) & 0x0F)) {
    last_[slot] = counter;  // resynchronize on the next frame
    return reject(Error::kCounter);
  }
  seen_[slot] = true;
  last_[slot] = counter;
  const uint8_t* d = f.data.data();
  switch (slot) {
    case 0: case 1: case 2: {
      crane_can_valve_command_main_t m{};
      crane_can_valve_command_main_unpack(&m, d, 8);  // the three valve messages share a layout
      if (!crane_can_valve_command_main_flow_command_is_in_range(m.flow_command) || m.flow_command == INT16_MIN) {
        return reject(Error::kRange);
      }
      out.valve[slot] = crane_can_valve_command_main_flow_command_decode(m.flow_command);
      break;
    }
    case 3: {
      crane_can_controller_heartbeat_t m{};
      crane_can_controller_heartbeat_unpack(&m, d, 8);
      if (!crane_can_controller_heartbeat_state_is_in_range(m.state)) return reject(Error::kRange);
      out.controller = static_cast<Controller>(m.state);
      out.controller_cycle = m.cycle;
      break;
    }
    case 4: {
      crane_can_cylinder_positions_t m{};
      crane_can_cylinder_positions_unpack(&m, d, 8);
      out.x_main = crane_can_cylinder_positions_x_main_decode(m.x_main);
      out.x_knuckle = crane_can_cylinder_positions_x_knuckle_decode(m.x_knuckle);
      out.x_telescope = crane_can_cylinder_positions_x_telescope_decode(m.x_telescope);
      break;
    }
    case 5: {
      crane_can_pressures_main_knuckle_t m{};
      crane_can_pressures_main_knuckle_unpack(&m, d, 8);
      out.p_a[0] = Pa(crane_can_pressures_main_knuckle_pa_main_decode(m.pa_main));
      out.p_b[0] = Pa(crane_can_pressures_main_knuckle_pb_main_decode(m.pb_main));
      out.p_a[1] = Pa(crane_can_pressures_main_knuckle_pa_knuckle_decode(m.pa_knuckle));
      out.p_b[1] = Pa(crane_can_pressures_main_knuckle_pb_knuckle_decode(m.pb_knuckle));
      break;
    }
    case 6: {
      crane_can_pressures_telescope_t m{};
      crane_can_pressures_telescope_unpack(&m, d, 8);
      if (!crane_can_pressures_telescope_pa_telescope_is_in_range(m.pa_telescope) ||
          !crane_can_pressures_telescope_pb_telescope_is_in_range(m.pb_telescope)) {
        return reject(Error::kRange);
      }
      out.p_a[2] = Pa(crane_can_pressures_telescope_pa_telescope_decode(m.pa_telescope));
      out.p_b[2] = Pa(crane_can_pressures_telescope_pb_telescope_decode(m.pb_telescope));
      break;
    }
    default: {
      crane_can_ecu_status_t m{};
      crane_can_ecu_status_unpack(&m, d, 8);
      if (!crane_can_ecu_status_state_is_in_range(m.state)) return reject(Error::kRange);
      out.ecu = static_cast<Ecu>(m.state);
      out.fault_code = m.fault_code;
      out.ecu_cycle = m.cycle;
    }
  }
  return Error::kNone;
}

std::string DescribeErrorFrame(const Frame& f) {
  const uint32_t c = f.id;
  const uint8_t* d = f.data.data();  // details, as far as the frame has them
  auto detail = [&](int i) -> uint8_t { return i < f.len ? d[i] : 0; };
  std::string out;
  auto add = [&](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (c & kErrBusOff) add("bus-off");
  if (c & kErrController) {
    std::string what;
    const uint8_t x = detail(1);
    const std::pair<uint8_t, const char*> bits[] = {{0x01, "RX overflow"}, {0x02, "TX overflow"},
                                                    {0x04, "RX error warning"}, {0x08, "TX error warning"},
                                                    {0x10, "RX error passive"}, {0x20, "TX error passive"},
                                                    {0x40, "back to error active"}};
    for (const auto& [bit, name] : bits)
      if (x & bit) what += (what.empty() ? "" : ", ") + std::string(name);
    add("controller problem" + (what.empty() ? std::string() : " (" + what + ")"));
  }
  if (c & kErrProtocol) {
    std::string what;
    const uint8_t x = detail(2);
    const std::pair<uint8_t, const char*> bits[] = {{0x01, "bit"},      {0x02, "form"},     {0x04, "stuff"},
                                                    {0x08, "bit0"},     {0x10, "bit1"},     {0x20, "overload"},
                                                    {0x40, "active error"}, {0x80, "on transmission"}};
    for (const auto& [bit, name] : bits)
      if (x & bit) what += (what.empty() ? "" : ", ") + std::string(name);
    add("protocol violation" + (what.empty() ? std::string() : " (" + what + ")"));
  }
  if (c & kErrAck) add("ACK error (no node acknowledged)");
  if (c & kErrBusError) add("bus error");
  if (c & kErrTxTimeout) add("TX timeout");
  if (c & kErrTransceiver) add(fmt::format("transceiver status {:02X}", detail(4)));
  if (c & kErrLostArbitration) add(fmt::format("lost arbitration at bit {}", detail(0)));
  if (c & kErrRestarted) add("controller restarted");
  if (c & kErrCounters) add(fmt::format("error counters TX {} RX {}", detail(6), detail(7)));
  if (c & ~0x3FFu) add(fmt::format("unknown error class {:08X}", c & ~0x3FFu));
  if (out.empty()) out = "no error class";
  return out;
}

std::string DescribeMalformed(const Frame& f) {
  if (f.received > 16) return "a read longer than 16 bytes (struct can_frame)";
  if (f.received < 16) return fmt::format("a {}-byte read, not 16 (struct can_frame)", f.received);
  return fmt::format("length field {} exceeds 8", f.dlc);
}

}  // namespace crane::can
