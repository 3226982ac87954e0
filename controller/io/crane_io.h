// The seam between the controller and a crane (simulated or real): what the
// crane's sensors give, what its valves take, and one small interface with
// time passed in, a status result and a lifecycle, in the manner of
// ros2_control's SystemInterface (read/write; configure, activate,
// deactivate, error). The controller sees nothing else.
//
// Lifecycle (the base class enforces it, so every backend behaves alike):
//
//   unconfigured --Configure--> inactive --Activate--> active
//        ^                        ^  |                   |
//        |                        |  +----Deactivate-----+
//      Reset                      |
//        |                   (any state) --Shutdown--> finalized
//      error <---- a fault in any call (latched; neutral from then on)
//
// - Read works while inactive or active (a controller may look before it drives).
// - Write sends the given command only while active; in every other state the
//   backend is handed the neutral command. Commands therefore flow only while
//   active, and a fault makes every later command neutral in the same call.
// - Deactivate and Shutdown send neutral once more before they return.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace crane::controller {

// Index of each function in the arrays below.
enum Function : int { kMain = 0, kKnuckle = 1, kTelescope = 2 };

struct CraneState {
  double time = 0.0;                    // [s]
  std::array<double, 3> position{};     // x_m, x_k (sensor coordinates), x_t [m]
  std::array<double, 3> p_a{}, p_b{};   // chamber pressures [Pa]
};

struct ValveCommand {
  std::array<double, 3> u{};  // [-1, 1], positive extends
};

enum class IoStatus {
  kOk,        // fresh data read / command accepted
  kNoData,    // nothing new this period (a real bus may lag)
  kFault,     // the crane reports a fault or the data cannot be trusted
  kClosed,    // the connection or simulation has ended, or the call is not allowed in this state
};

enum class Lifecycle { kUnconfigured, kInactive, kActive, kFinalized, kError };
const char* ToString(Lifecycle l);

class CraneInterface {
 public:
  virtual ~CraneInterface() = default;

  // unconfigured -> inactive: connect, check the crane is there [time: s].
  IoStatus Configure(double time);
  // inactive -> active: commands flow from the next Write.
  IoStatus Activate(double time);
  // active -> inactive: neutral goes out.
  IoStatus Deactivate(double time);
  // any -> finalized (error stays error): neutral goes out, the crane is told the controller ends.
  IoStatus Shutdown(double time);
  // any -> unconfigured, the fault cleared: the operator's explicit reset
  // (nothing is sent); Configure and Activate again to drive.
  void Reset();

  // Fills `state` with the sensors at `time` [s]; `period` [s] since the last read.
  IoStatus Read(double time, double period, CraneState& state);
  // Sends the valve commands (neutral unless active), to hold until the next write.
  IoStatus Write(double time, double period, const ValveCommand& command);

  Lifecycle lifecycle() const { return lifecycle_; }
  bool faulted() const { return lifecycle_ == Lifecycle::kError; }
  // Why the interface went to error, with the time: "" while healthy.
  const std::string& fault() const { return fault_; }
  // Latches a fault at `time` [s]: lifecycle error, `fault()` set (the first
  // reason wins). Backends call it on what they detect; a supervisor (the
  // tracking watchdog) on what it does.
  void Fail(std::string_view why, double time);

 protected:
  // Backends implement these; each may call Fail. A hook returning kFault
  // without a Fail is failed with a generic reason.
  virtual IoStatus OnConfigure(double /*time*/) { return IoStatus::kOk; }
  virtual IoStatus OnActivate(double /*time*/) { return IoStatus::kOk; }
  virtual void OnReset() {}
  virtual IoStatus DoRead(double time, double period, CraneState& state) = 0;
  // `command` is already neutral unless the interface is active.
  virtual IoStatus DoWrite(double time, double period, const ValveCommand& command) = 0;

  // True once Activate has succeeded since the last Configure (for a backend's status reporting).
  bool was_active() const { return was_active_; }

 private:
  IoStatus Checked(IoStatus s, double time, const char* what);

  Lifecycle lifecycle_ = Lifecycle::kUnconfigured;
  bool was_active_ = false;
  std::string fault_;
};

}  // namespace crane::controller
