// The seam between the controller and a crane (simulated or real): what the
// crane's sensors give, what its valves take, and one small interface with
// time passed in and a status result, in the manner of ros2_control's
// SystemInterface read/write. The controller sees nothing else.
#pragma once

#include <array>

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
  kClosed,    // the connection or simulation has ended
};

class CraneInterface {
 public:
  virtual ~CraneInterface() = default;
  // Fills `state` with the sensors at `time` [s]; `period` [s] since the last read.
  virtual IoStatus Read(double time, double period, CraneState& state) = 0;
  // Sends the valve commands, to hold until the next write.
  virtual IoStatus Write(double time, double period, const ValveCommand& command) = 0;
};

}  // namespace crane::controller
