// Pin length of a cylinder linkage as a function of its joint angle, for the
// simulation's cyclic use: tabulated once from the exact inverse of eq. 28
// and evaluated by cubic Hermite interpolation (~20 ns, error < 1e-9 m).
#pragma once

#include <vector>

#include "kinematics/linkage.h"

namespace crane::kinematics {

class LinkageTable {
 public:
  // Tabulates angles from JointAngle(pin_lo) to JointAngle(pin_hi); throws
  // std::invalid_argument if the linkage cannot close there.
  LinkageTable(const LinkageLengths& l, double pin_lo, double pin_hi, int intervals = 512);

  double angle_min() const { return angle0_; }
  double angle_max() const { return angle0_ + step_ * (static_cast<int>(length_.size()) - 1); }

  // Pin length [m] and its slope d(length)/d(angle) [m/rad]; beyond the
  // table the end values extrapolate linearly.
  void Eval(double angle, double& length, double& slope) const;

 private:
  double angle0_ = 0.0, step_ = 0.0;
  std::vector<double> length_, slope_;
};

}  // namespace crane::kinematics
