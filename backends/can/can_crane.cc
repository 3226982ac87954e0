#include "backends/can/can_crane.h"

#include <fmt/format.h>

namespace crane::can {

using controller::IoStatus;

CanCrane::CanCrane(Transport& bus, double period, SafetyConfig safety, std::FILE* candump)
    : bus_(bus), period_(period), safety_(safety), candump_(candump) {}

void CanCrane::Log(double time, const Frame& f, const std::string& note) {
  if (!candump_) return;
  fmt::print(candump_, "{}\n", CandumpLine(time, bus_.name(), f));
  if (!note.empty()) fmt::print(candump_, "# {}\n", note);  // a comment: candump tools and crane replay skip it
}

void CanCrane::Latch(const std::string& why, double time) {
  if (fault_.empty()) fault_ = fmt::format("t = {:.2f} s: {}", time, why);
}

void CanCrane::Reset() {
  fault_.clear();
  decoder_.Resync();
  have_data_ = false;
  last_positions_ = last_pressures_ = last_telescope_ = -1e300;
}

IoStatus CanCrane::Read(double time, double, controller::CraneState& state) {
  Frame f;
  try {
    for (int n = 0;; ++n) {
      if (!bus_.Receive(f, 0.0)) break;
      if (n == kMaxFramesPerRead) {  // more than the bus can carry in a cycle: never drain forever
        Log(time, f, "not read: the cycle's bound");
        Latch(fmt::format("more than {} frames in one cycle", kMaxFramesPerRead), time);
        break;
      }
      const Error e = decoder_.Decode(f, signals_);
      switch (e) {
        case Error::kNone:
          Log(time, f);
          break;
        case Error::kUnknownId:
        case Error::kForeign:  // other traffic on the bus is not ours to judge
          Log(time, f, fmt::format("ignored: {}", ToString(e)));
          continue;
        case Error::kErrorFrame:
          if (f.id == kErrLostArbitration) {  // how a shared bus works, not an error (docs/can.md)
            Log(time, f, "ignored: error frame: " + DescribeErrorFrame(f));
            continue;
          }
          Log(time, f, "rejected: error frame: " + DescribeErrorFrame(f));
          Latch("error frame: " + DescribeErrorFrame(f), time);
          continue;
        case Error::kMalformed:
          Log(time, f);  // a comment line naming why
          Latch("malformed frame: " + DescribeMalformed(f), time);
          continue;
        default: {
          const std::string why = fmt::format("frame {:08X} rejected: {}", f.id, ToString(e));
          Log(time, f, "rejected: " + std::string(ToString(e)));
          Latch(why, time);
          continue;
        }
      }
      if (f.id == kPositions) last_positions_ = time;
      if (f.id == kPressuresMainKnuckle) last_pressures_ = time;
      if (f.id == kPressuresTelescope) last_telescope_ = time;
      if (f.id == kEcuStatus && signals_.ecu == Ecu::kFault) {
        Latch(fmt::format("the crane ECU reports fault {}", signals_.fault_code), time);
      }
    }
  } catch (const TransportError& e) {
    Latch(e.what(), time);
  }
  const double stale = (safety_.max_missed_cycles + 0.5) * period_;
  const bool started = last_positions_ > -1e299 && last_pressures_ > -1e299 && last_telescope_ > -1e299;
  if (started) have_data_ = true;
  if (have_data_) {
    if (time - last_positions_ > stale || time - last_pressures_ > stale || time - last_telescope_ > stale) {
      Latch(fmt::format("no sensor frame for more than {} cycles", safety_.max_missed_cycles), time);
    }
  } else if (time > stale) {
    Latch("no sensor frames from the crane", time);
  }
  state.time = time;
  state.position = {signals_.x_main, signals_.x_knuckle, signals_.x_telescope};
  for (int i = 0; i < 3; ++i) {
    state.p_a[i] = signals_.p_a[i];
    state.p_b[i] = signals_.p_b[i];
    if (have_data_ && (state.position[i] < safety_.x_min[i] || state.position[i] > safety_.x_max[i])) {
      Latch(fmt::format("cylinder {} at {:.4f} m is outside its plausible range", i, state.position[i]), time);
    }
    if (have_data_ && (state.p_a[i] < safety_.p_min || state.p_a[i] > safety_.p_max || state.p_b[i] < safety_.p_min ||
                       state.p_b[i] > safety_.p_max)) {
      Latch(fmt::format("a pressure of cylinder {} is outside its plausible range", i), time);
    }
  }
  return faulted() ? IoStatus::kFault : (have_data_ ? IoStatus::kOk : IoStatus::kNoData);
}

IoStatus CanCrane::Write(double time, double, const controller::ValveCommand& command) {
  try {
    for (int v = 0; v < 3; ++v) {
      const Frame f = encoder_.ValveCommand(v, faulted() ? 0.0 : command.u[v]);  // neutral once faulted
      bus_.Send(f);
      Log(time, f);
    }
    const Frame hb = encoder_.Heartbeat(faulted() ? Controller::kFault : Controller::kRunning);
    bus_.Send(hb);
    Log(time, hb);
  } catch (const TransportError& e) {
    Latch(e.what(), time);
    return IoStatus::kFault;
  }
  return faulted() ? IoStatus::kFault : IoStatus::kOk;
}

}  // namespace crane::can
