#include "backends/can/can_crane.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace crane::can {

using controller::IoStatus;
using controller::Lifecycle;

namespace {
double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// The ranges are the deploy configuration's: an empty one is a caller's bug, not a crane's fault.
const SafetyConfig& CheckedRanges(const SafetyConfig& s) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(s.x_min[i]) || !std::isfinite(s.x_max[i]) || !(s.x_max[i] > s.x_min[i])) {
      throw std::invalid_argument(fmt::format("CanCrane: cylinder {}'s plausible range [{}, {}] m is empty: the deploy "
                                              "configuration gives it (deploy.position_min, deploy.position_max)",
                                              i, s.x_min[i], s.x_max[i]));
    }
  }
  return s;
}
}  // namespace

CanCrane::CanCrane(Transport& bus, CanCraneOptions options) : bus_(bus), o_(std::move(options)) {
  CheckedRanges(o_.safety);
}

CanCrane::CanCrane(Transport& bus, double period, SafetyConfig safety, std::FILE* candump) : bus_(bus) {
  o_.period = period;
  o_.safety = CheckedRanges(safety);
  o_.candump = candump;
}

void CanCrane::Log(double time, const Frame& f, LogNote note, Error e) {
  const FrameRecord r{time, f, note, e};
  if (o_.frame_log) o_.frame_log(r);
  // The note is a comment line: candump tools and crane replay skip it.
  if (o_.candump) fmt::print(o_.candump, "{}\n", CandumpRecord(bus_.name(), r));
}

bool CanCrane::Receive(double time, Frame& f, double timeout_s) {
  try {
    return bus_.Receive(f, timeout_s);
  } catch (const TransportError& e) {
    Fail(e.what(), time);
    return false;
  }
}

uint16_t CanCrane::CycleAt(double time) const {
  return static_cast<uint16_t>(static_cast<uint64_t>(std::llround(std::max(0.0, time) / o_.period)) & 0xFFFF);
}

Controller CanCrane::HeartbeatState() const {
  switch (lifecycle()) {
    case Lifecycle::kActive: return Controller::kRunning;
    case Lifecycle::kError: return Controller::kFault;
    case Lifecycle::kFinalized: return Controller::kStopping;
    default: return Controller::kInit;
  }
}

void CanCrane::OnReset() {
  decoder_.Resync();
  have_data_ = have_set_ = ecu_ready_ = false;
  got_positions_ = got_pressures_ = got_telescope_ = false;
  last_positions_ = last_pressures_ = last_telescope_ = -1e300;
}

double CanCrane::Now() const { return o_.clock ? o_.clock() : WallSeconds(); }

bool CanCrane::StopAsked() {
  if (o_.stop && !stopped_) stopped_ = o_.stop->load();
  return stopped_ != 0;
}

void CanCrane::Ingest(double time, const Frame& f) {
  const Error e = decoder_.Decode(f, signals_);
  ++heard_;
  switch (e) {
    case Error::kNone:
      ++accepted_;
      Log(time, f);
      break;
    case Error::kUnknownId:
    case Error::kForeign:  // other traffic on the bus is not ours to judge
      Log(time, f, LogNote::kIgnored, e);
      return;
    case Error::kErrorFrame:
      if (f.id == kErrLostArbitration) {  // how a shared bus works, not an error (docs/can.md)
        Log(time, f, LogNote::kIgnoredErrorFrame);
        return;
      }
      Log(time, f, LogNote::kRejectedErrorFrame);
      Fail("error frame: " + DescribeErrorFrame(f), time);
      return;
    case Error::kMalformed:
      Log(time, f);  // a comment line naming why
      Fail("malformed frame: " + DescribeMalformed(f), time);
      return;
    default:
      Log(time, f, LogNote::kRejected, e);
      Fail(fmt::format("frame {:08X} rejected: {}", f.id, ToString(e)), time);
      return;
  }
  if (f.id == kPositions) last_positions_ = time, got_positions_ = true;
  if (f.id == kPressuresMainKnuckle) last_pressures_ = time, got_pressures_ = true;
  if (f.id == kPressuresTelescope) last_telescope_ = time, got_telescope_ = true;
  if (f.id == kEcuStatus) {
    if (signals_.ecu == Ecu::kFault) Fail(fmt::format("the crane ECU reports fault {}", signals_.fault_code), time);
    ecu_ready_ = signals_.ecu == Ecu::kReady;
    // A set is the three sensor messages and then the status that closes it.
    if (got_positions_ && got_pressures_ && got_telescope_) {
      have_set_ = new_set_ = true;
      set_cycle_ = signals_.ecu_cycle;
    }
    got_positions_ = got_pressures_ = got_telescope_ = false;
  }
}

IoStatus CanCrane::OnConfigure(double time) {
  OnReset();
  if (o_.handshake_timeout_s <= 0) return IoStatus::kOk;
  const double start = Now();
  double next_hello = 0.0, next_progress = 1.0;
  for (;;) {
    const double waited = Now() - start;
    if (have_set_ && ecu_ready_ && (!o_.sync || set_cycle_ == CycleAt(time))) return IoStatus::kOk;
    if (faulted()) return IoStatus::kFault;
    if (StopAsked()) return IoStatus::kClosed;
    if (waited >= o_.handshake_timeout_s) break;
    if (waited >= next_hello) {  // "here, not driving": a synchronous ECU answers each with its sensor set
      try {
        const Frame hb = encoder_.Heartbeat(Controller::kInit, CycleAt(time));
        bus_.Send(hb);
        Log(time, hb);
      } catch (const TransportError& e) {
        Fail(e.what(), time);
        return IoStatus::kFault;
      }
      next_hello = waited + 0.05;
    }
    if (o_.progress && waited >= next_progress) {
      o_.progress(waited);
      next_progress += 1.0;
    }
    Frame f;
    const double wait = std::min({kStopPoll_s, next_hello - waited, o_.handshake_timeout_s - waited});
    if (Receive(time, f, std::max(wait, 0.0))) Ingest(time, f);
  }
  Fail(fmt::format("no crane ECU on {}: waited {:g} s for its EcuStatus (0x{:08X}, Ready) after a complete set of "
                   "CylinderPositions (0x{:08X}), PressuresMainKnuckle (0x{:08X}) and PressuresTelescope (0x{:08X}){}; "
                   "{} frames heard, {} of them valid frames of ours",
                   bus_.name(), o_.handshake_timeout_s, kEcuStatus, kPositions, kPressuresMainKnuckle,
                   kPressuresTelescope, o_.sync ? " for cycle 0" : "", heard_, accepted_),
       time);
  return IoStatus::kFault;
}

IoStatus CanCrane::OnActivate(double) {
  new_set_ = paced_ = false;  // the pace is judged from the loop's first cycle, not the handshake's wait
  return IoStatus::kOk;
}

void CanCrane::CheckEcuPace(double time) {
  if (!new_set_ || lifecycle() != Lifecycle::kActive) return;
  new_set_ = false;
  const auto lead = static_cast<int16_t>(static_cast<uint16_t>(set_cycle_ - CycleAt(time)));
  if (!paced_) {
    paced_ = true;
    lead_ = best_lead_ = lead;
  } else {
    lead_ += static_cast<int16_t>(static_cast<uint16_t>(lead - last_lead_));  // unwrapped
    best_lead_ = std::max(best_lead_, lead_);
  }
  last_lead_ = lead;
  if (best_lead_ - lead_ > o_.safety.max_missed_cycles) {
    Fail(fmt::format("the crane ECU lags: its sensor set of cycle {} came at our cycle {}, {} cycles behind the pace "
                     "it kept (more than {})",
                     set_cycle_, CycleAt(time), best_lead_ - lead_, o_.safety.max_missed_cycles),
         time);
  }
}

IoStatus CanCrane::DoRead(double time, double, controller::CraneState& state) {
  Frame f;
  if (o_.sync) {
    // Wait for this cycle's set; older sets (answers to repeated hellos) pass through on the way.
    const uint16_t want = CycleAt(time);
    const double start = Now();
    while (!(have_set_ && set_cycle_ == want) && !faulted()) {
      const double left = o_.sync_timeout_s - (Now() - start);
      if (left <= 0) {
        Fail(fmt::format("sync: no sensor set for cycle {} within {:g} s on {}", want, o_.sync_timeout_s, bus_.name()),
             time);
        break;
      }
      if (StopAsked()) return IoStatus::kClosed;  // the caller ends the run: neutral, Stopping
      if (Receive(time, f, std::min(left, kStopPoll_s))) Ingest(time, f);
    }
    have_data_ = have_set_;
  } else {
    for (int n = 0; Receive(time, f, 0.0); ++n) {  // after a fault too: every frame of the cycle is logged
      if (n == kMaxFramesPerRead) {  // more than the bus can carry in a cycle: never drain forever
        Log(time, f, LogNote::kNotRead);
        Fail(fmt::format("more than {} frames in one cycle", kMaxFramesPerRead), time);
        break;
      }
      Ingest(time, f);
    }
    const double stale = (o_.safety.max_missed_cycles + 0.5) * o_.period;
    const bool started = last_positions_ > -1e299 && last_pressures_ > -1e299 && last_telescope_ > -1e299;
    if (started) have_data_ = true;
    if (have_data_) {
      if (time - last_positions_ > stale || time - last_pressures_ > stale || time - last_telescope_ > stale) {
        Fail(fmt::format("no sensor frame for more than {} cycles", o_.safety.max_missed_cycles), time);
      }
    } else if (time > stale) {
      Fail("no sensor frames from the crane", time);
    }
    CheckEcuPace(time);
  }
  state.time = time;
  state.position = {signals_.x_main, signals_.x_knuckle, signals_.x_telescope};
  const auto& s = o_.safety;
  for (int i = 0; i < 3 && have_data_; ++i) {
    state.p_a[i] = signals_.p_a[i];
    state.p_b[i] = signals_.p_b[i];
    if (state.position[i] < s.x_min[i] || state.position[i] > s.x_max[i]) {
      Fail(fmt::format("cylinder {} at {:.4f} m is outside its plausible range [{}, {}] m", i, state.position[i],
                       s.x_min[i], s.x_max[i]),
           time);
    }
    if (state.p_a[i] < s.p_min || state.p_a[i] > s.p_max || state.p_b[i] < s.p_min || state.p_b[i] > s.p_max) {
      Fail(fmt::format("a pressure of cylinder {} ({:.1f} / {:.1f} bar) is outside its plausible range", i,
                       state.p_a[i] * 1e-5, state.p_b[i] * 1e-5),
           time);
    }
  }
  return faulted() ? IoStatus::kFault : (have_data_ ? IoStatus::kOk : IoStatus::kNoData);
}

IoStatus CanCrane::DoWrite(double time, double, const controller::ValveCommand& command) {
  try {
    for (int v = 0; v < 3; ++v) {
      const Frame f = encoder_.ValveCommand(v, command.u[v]);  // neutral unless active (the base's rule)
      bus_.Send(f);
      Log(time, f);
    }
    const Frame hb = encoder_.Heartbeat(HeartbeatState(), CycleAt(time));
    bus_.Send(hb);
    Log(time, hb);
  } catch (const TransportError& e) {
    Fail(e.what(), time);
    return IoStatus::kFault;
  }
  return IoStatus::kOk;
}

}  // namespace crane::can
