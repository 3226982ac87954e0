#include "backends/can/fault_proxy.h"

#include <poll.h>

#include <stdexcept>

#include <algorithm>
#include <chrono>
#include <deque>
#include <fmt/format.h>
#include <random>

#include "backends/can/codec.h"
#include "core/errors.h"
#include "core/number.h"

namespace crane::can {
namespace {

double Now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

constexpr const char* kNames[kInjectionKinds] = {"drop", "delay", "duplicate", "corrupt", "bus-off", "error-passive"};

bool IsErrorFrame(int kind) { return kind >= static_cast<int>(Injection::kBusOff); }

}  // namespace

const char* ToString(Injection i) { return kNames[static_cast<int>(i)]; }

Frame InjectedErrorFrame(Injection i) {
  Frame e;
  e.kind = Kind::kError;
  e.extended = true;
  e.len = 8;  // CAN_ERR_DLC
  switch (i) {
    case Injection::kBusOff: e.id = kErrBusOff; break;
    case Injection::kErrorPassive:
      e.id = kErrController | kErrCounters;
      e.data[1] = 0x10 | 0x20;  // CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE
      e.data[6] = e.data[7] = 128;  // TX and RX error counters: 128 is where error passive begins
      break;
    default: throw std::logic_error(fmt::format("{} is not an error frame", ToString(i)));
  }
  return e;
}

ScheduledInjection ParseInjection(const std::string& text) {
  ScheduledInjection s;
  const size_t at = text.find('@');
  const std::string kind = text.substr(0, at);
  int k = -1;
  for (int i = 0; i < kInjectionKinds; ++i)
    if (kind == kNames[i]) k = i;
  std::string where = at == std::string::npos ? "" : text.substr(at + 1);
  if (where.rfind("ecu:", 0) == 0) {
    s.to_ecu = true;
    where = where.substr(4);
  }
  long n = 0;
  bool digits = !where.empty() && where.size() <= 9;
  for (char c : where) digits = digits && c >= '0' && c <= '9';
  if (digits) n = static_cast<long>(*ParseNumber(where));  // at most 9 digits: exact in a double
  if (k < 0 || !digits || n < 1) {
    throw InputError(fmt::format("--inject '{}': expected KIND@N or KIND@ecu:N with KIND drop, delay, duplicate, "
                                 "corrupt, bus-off or error-passive and N a frame number from 1",
                                 text));
  }
  if (s.to_ecu && IsErrorFrame(k)) {
    throw InputError(fmt::format("--inject '{}': an error frame is a report of the controller's own CAN interface, "
                                 "injected toward the controller only ({}@N)",
                                 text, kNames[k]));
  }
  s.kind = static_cast<Injection>(k);
  s.frame = n;
  return s;
}

ProxyResult RunProxy(const ProxyOptions& o) {
  ProxyResult r;
  auto ctl = OpenTransport(o.controller_side);
  auto ecu = OpenTransport(o.ecu_side);
  // One random stream per direction: the n-th frame of a direction gets the same draw whatever the
  // two directions' interleaving on this machine (so a seed gives the same run on any load).
  std::mt19937_64 rng_to_ecu(o.seed), rng_to_controller(o.seed ^ 0x9E3779B97F4A7C15ull);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  struct Held {
    double due;
    Frame f;
    bool to_ecu;
  };
  std::deque<Held> held;
  uint16_t ecu_cycle = 0;
  double last_frame = Now(), ending_at = -1;
  auto say = [&](const std::string& s) {
    if (o.say) o.say(s);
  };
  // Frames are counted, and faults injected, from the controller's first Running heartbeat on:
  // the start-up handshake's length depends on when each side came up, what follows does not.
  bool running = false;
  auto forward = [&](const Frame& in, bool to_ecu) {
    Transport& out = to_ecu ? *ecu : *ctl;
    if (!running) {
      running = to_ecu && in.kind == Kind::kData && in.id == kHeartbeat && in.len == 8 && (in.data[0] & 0x0F) == 1;
      if (!running) {
        out.Send(in);
        return;
      }
    }
    const long n = to_ecu ? ++r.to_ecu : ++r.to_controller;
    if (!to_ecu && in.kind == Kind::kData && in.id == kEcuStatus && in.len == 8) {
      ecu_cycle = static_cast<uint16_t>(in.data[2] | (in.data[3] << 8));  // Cycle: bits 16-31, little endian
    }
    if (to_ecu && in.kind == Kind::kData && in.id == kHeartbeat && in.len == 8) {
      const int state = in.data[0] & 0x0F;
      if ((state == 2 || state == 3) && ending_at < 0) ending_at = Now() + 0.5;  // Fault or Stopping
    }
    int pick = -1;
    for (const auto& s : o.exact)
      if (s.to_ecu == to_ecu && s.frame == n) pick = static_cast<int>(s.kind);
    std::mt19937_64& rng = to_ecu ? rng_to_ecu : rng_to_controller;
    const double u = uni(rng);
    const uint64_t byte = rng();  // drawn for every frame, used if it is corrupted
    if (pick < 0) {
      double acc = 0;
      for (int i = 0; i < 4 && pick < 0; ++i)
        if (u < (acc += o.rate[i])) pick = i;
    }
    Frame f = in;
    if (pick >= 0) {
      ++r.injected[pick];
      say(fmt::format("proxy: {} {} {} toward the {} ({:08X}); the ECU's last cycle {}", kNames[pick],
                      IsErrorFrame(pick) ? "before frame" : "frame", n, to_ecu ? "ECU" : "controller", in.id,
                      ecu_cycle));
    }
    if (pick >= 0 && IsErrorFrame(pick)) out.Send(InjectedErrorFrame(static_cast<Injection>(pick)));  // then the frame
    switch (pick) {
      case 0: return;  // dropped
      case 1: held.push_back({Now() + o.delay_s, f, to_ecu}); return;
      case 2: out.Send(f); break;  // and once more below
      case 3: f.data[byte % 7] ^= 0x04; break;  // a data bit (bytes 0-6; 7 is the checksum)
      default: break;
    }
    out.Send(f);
  };
  pollfd fds[2] = {{ctl->fd(), POLLIN, 0}, {ecu->fd(), POLLIN, 0}};
  while (r.ended.empty()) {
    if (o.stop && o.stop->load()) {
      r.ended = "stopped by a signal";
      break;
    }
    const double now = Now();
    while (!held.empty() && held.front().due <= now) {  // delayed frames, in order
      (held.front().to_ecu ? *ecu : *ctl).Send(held.front().f);
      held.pop_front();
    }
    if (ending_at > 0 && now >= ending_at && held.empty()) {
      r.ended = "the controller stopped";
      break;
    }
    if (now - last_frame > o.idle_s) {
      r.ended = fmt::format("no frame for {:.0f} s", o.idle_s);
      break;
    }
    double wait = 0.05;
    if (!held.empty()) wait = std::min(wait, std::max(0.0, held.front().due - now));
    fds[0].revents = fds[1].revents = 0;
    if (poll(fds, 2, static_cast<int>(wait * 1000.0 + 0.999)) <= 0) continue;
    Frame f;
    for (int n = 0; n < 64 && ctl->Receive(f, 0.0); ++n) forward(f, true), last_frame = Now();
    for (int n = 0; n < 64 && ecu->Receive(f, 0.0); ++n) forward(f, false), last_frame = Now();
  }
  return r;
}

}  // namespace crane::can
