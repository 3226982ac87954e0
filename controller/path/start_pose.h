// Where a path starts on a real crane: at the pose the sensors measure, not
// the one a scenario names. A crane that is close to the named start begins
// its path from where it is (so no valve steps open at start-up); one that
// is farther than the tolerance is refused, because an automatic move of a
// loaded crane to a pose the operator did not drive it to is a hazard
// (docs/can.md, "Start pose").
#pragma once

#include <cmath>
#include <fmt/format.h>
#include <string>

#include "controller/path/trajectory.h"

namespace crane::controller {

// "" when every cylinder of `measured` is within `tolerance` [m] of `from`,
// else a message naming both poses and the cylinder at fault.
inline std::string StartPoseError(const Vec3& from, const Vec3& measured, double tolerance) {
  static const char* names[3] = {"main", "knuckle", "telescope"};
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(measured[i] - from[i]) <= tolerance)) {
      return fmt::format("the crane is at [{:.4f}, {:.4f}, {:.4f}] m, the scenario's path.from is [{:.4f}, {:.4f}, "
                         "{:.4f}] m: the {} cylinder is {:.1f} mm off, more than the start tolerance of {:.1f} mm "
                         "(drive the crane to the start, or set deploy.start_tolerance)",
                         measured[0], measured[1], measured[2], from[0], from[1], from[2], names[i],
                         1e3 * std::abs(measured[i] - from[i]), 1e3 * tolerance);
    }
  }
  return "";
}

// Raised by the tracking watchdog after `cycles` cycles in a row with
// |modified reference - measured| above `limit` [m] on a cylinder.
class TrackingWatchdog {
 public:
  TrackingWatchdog(double limit, int cycles) : limit_(limit), cycles_(cycles) {}
  // One cycle; true (with `why` filled) on the cycle the watchdog trips.
  bool Update(const Vec3& reference, const Vec3& measured, std::string& why) {
    int worst = -1;
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(reference[i] - measured[i]) <= limit_)) worst = i;
    count_ = worst >= 0 ? count_ + 1 : 0;
    if (count_ != cycles_) return false;
    static const char* names[3] = {"main", "knuckle", "telescope"};
    why = fmt::format("tracking error: the {} cylinder is {:.1f} mm from its reference for {} cycles (limit {:.1f} mm)",
                      names[worst], 1e3 * std::abs(reference[worst] - measured[worst]), cycles_, 1e3 * limit_);
    return true;
  }

 private:
  double limit_;
  int cycles_, count_ = 0;
};

}  // namespace crane::controller
