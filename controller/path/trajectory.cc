#include "controller/path/trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crane::controller {

Trajectory::Trajectory(const Vec3& from, const Vec3& to, double t0, double duration)
    : from_(from), to_(to), t0_(t0), duration_(duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) throw std::invalid_argument("trajectory duration must be > 0");
}

double Trajectory::Duration(const Vec3& from, const Vec3& to, const Vec3& v_max, double fraction) {
  double t = 0.0;
  for (int i = 0; i < 3; ++i) t = std::max(t, 1.875 * std::abs(to[i] - from[i]) / (fraction * v_max[i]));
  return std::max(t, 1e-3);
}

PathSample Trajectory::Sample(double t) const {
  const double tau = std::clamp((t - t0_) / duration_, 0.0, 1.0);
  const double s = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
  const double ds = (tau <= 0.0 || tau >= 1.0) ? 0.0 : 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau) / duration_;
  PathSample out;
  for (int i = 0; i < 3; ++i) {
    out.position[i] = from_[i] + (to_[i] - from_[i]) * s;
    out.velocity[i] = (to_[i] - from_[i]) * ds;
  }
  return out;
}

}  // namespace crane::controller
