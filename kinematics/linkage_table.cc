#include "kinematics/linkage_table.h"

#include <cmath>
#include <stdexcept>

namespace crane::kinematics {

LinkageTable::LinkageTable(const LinkageLengths& l, double pin_lo, double pin_hi, int intervals) {
  const auto a0 = JointAngle(l, pin_lo), a1 = JointAngle(l, pin_hi);
  if (!a0 || !a1 || !(*a1 > *a0) || intervals < 2) {
    throw std::invalid_argument("linkage cannot be tabulated over the given pin lengths");
  }
  angle0_ = *a0;
  step_ = (*a1 - *a0) / intervals;
  length_.resize(intervals + 1);
  slope_.resize(intervals + 1);
  for (int i = 0; i <= intervals; ++i) {
    const double angle = std::min(angle0_ + step_ * i, *a1);
    const auto x = PinLengthExact(l, angle, pin_lo, pin_hi);
    const auto s = x ? JointAngleSlope(l, *x) : std::nullopt;
    if (!x || !s || !(*s > 0)) throw std::invalid_argument("linkage is not monotonic over the given pin lengths");
    length_[i] = *x;
    slope_[i] = 1.0 / *s;
  }
}

void LinkageTable::Eval(double angle, double& length, double& slope) const {
  const int last = static_cast<int>(length_.size()) - 1;
  const double u = (angle - angle0_) / step_;
  if (u <= 0.0) {
    slope = slope_[0];
    length = length_[0] + slope * (angle - angle0_);
    return;
  }
  if (u >= last) {
    slope = slope_[last];
    length = length_[last] + slope * (angle - angle_max());
    return;
  }
  const int i = static_cast<int>(u);
  const double t = u - i, t2 = t * t, t3 = t2 * t;
  const double y0 = length_[i], y1 = length_[i + 1];
  const double m0 = slope_[i] * step_, m1 = slope_[i + 1] * step_;
  length = (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * y1 + (t3 - t2) * m1;
  slope = ((6 * t2 - 6 * t) * y0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * y1 + (3 * t2 - 2 * t) * m1) / step_;
}

}  // namespace crane::kinematics
