#include "controller/io/crane_io.h"

#include <fmt/format.h>

namespace crane::controller {

const char* ToString(Lifecycle l) {
  switch (l) {
    case Lifecycle::kUnconfigured: return "unconfigured";
    case Lifecycle::kInactive: return "inactive";
    case Lifecycle::kActive: return "active";
    case Lifecycle::kFinalized: return "finalized";
    case Lifecycle::kError: return "error";
  }
  return "?";
}

void CraneInterface::Fail(std::string_view why, double time) {
  if (fault_.empty()) fault_ = fmt::format("t = {:.2f} s: {}", time, why);
  lifecycle_ = Lifecycle::kError;
}

IoStatus CraneInterface::Checked(IoStatus s, double time, const char* what) {
  if (s == IoStatus::kFault && !faulted()) Fail(fmt::format("{} failed", what), time);
  return faulted() ? IoStatus::kFault : s;
}

IoStatus CraneInterface::Configure(double time) {
  if (lifecycle_ != Lifecycle::kUnconfigured) return faulted() ? IoStatus::kFault : IoStatus::kClosed;
  was_active_ = false;
  const IoStatus s = Checked(OnConfigure(time), time, "configure");
  if (s == IoStatus::kOk) lifecycle_ = Lifecycle::kInactive;
  return s;
}

IoStatus CraneInterface::Activate(double time) {
  if (lifecycle_ != Lifecycle::kInactive) return faulted() ? IoStatus::kFault : IoStatus::kClosed;
  const IoStatus s = Checked(OnActivate(time), time, "activate");
  if (s == IoStatus::kOk) {
    lifecycle_ = Lifecycle::kActive;
    was_active_ = true;
  }
  return s;
}

IoStatus CraneInterface::Deactivate(double time) {
  if (lifecycle_ != Lifecycle::kActive) return faulted() ? IoStatus::kFault : IoStatus::kClosed;
  lifecycle_ = Lifecycle::kInactive;
  return Write(time, 0.0, ValveCommand{});
}

IoStatus CraneInterface::Shutdown(double time) {
  if (lifecycle_ == Lifecycle::kUnconfigured || lifecycle_ == Lifecycle::kFinalized) {
    if (lifecycle_ == Lifecycle::kUnconfigured) lifecycle_ = Lifecycle::kFinalized;
    return IoStatus::kClosed;
  }
  if (!faulted()) lifecycle_ = Lifecycle::kFinalized;
  return Write(time, 0.0, ValveCommand{});
}

void CraneInterface::Reset() {
  fault_.clear();
  lifecycle_ = Lifecycle::kUnconfigured;
  was_active_ = false;
  OnReset();
}

IoStatus CraneInterface::Read(double time, double period, CraneState& state) {
  if (faulted()) return IoStatus::kFault;
  if (lifecycle_ != Lifecycle::kInactive && lifecycle_ != Lifecycle::kActive) return IoStatus::kClosed;
  return Checked(DoRead(time, period, state), time, "read");
}

IoStatus CraneInterface::Write(double time, double period, const ValveCommand& command) {
  if (lifecycle_ == Lifecycle::kUnconfigured) return IoStatus::kClosed;
  const bool drive = lifecycle_ == Lifecycle::kActive;
  const IoStatus s = DoWrite(time, period, drive ? command : ValveCommand{});
  if (s == IoStatus::kFault && !faulted()) {
    Fail("write failed", time);
    DoWrite(time, period, ValveCommand{});  // the first fault's neutral goes out in the same call
  }
  return faulted() ? IoStatus::kFault : s;
}

}  // namespace crane::controller
