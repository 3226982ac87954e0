// Path generation in actuator space (Figure 3): all three cylinders move from
// start to end together, each along a quintic (minimum-jerk) profile of the
// same duration, so that velocity and acceleration are smooth and zero at
// both ends. Preallocated, no allocation when sampled.
#pragma once

#include <array>

namespace crane::controller {

using Vec3 = std::array<double, 3>;  // main, knuckle, telescope

// A cylinder's reference slower than this [m/s] is not moving for the blocks that ask (the
// integral action, the payload adaptation's gate, the compression feedforward): 1 mm/s.
inline constexpr double kMovingReference = 1e-3;

struct PathSample {
  Vec3 position{};  // [m]
  Vec3 velocity{};  // [m/s]
};

class Trajectory {
 public:
  Trajectory() = default;
  // From `from` to `to` [m], starting at t0 [s] and lasting `duration` [s] (> 0).
  Trajectory(const Vec3& from, const Vec3& to, double t0, double duration);

  // The shortest duration [s] at which no cylinder's peak velocity exceeds
  // `fraction` of its limit v_max[i] [m/s] (peak of a quintic: 1.875 dx / T).
  static double Duration(const Vec3& from, const Vec3& to, const Vec3& v_max, double fraction);

  PathSample Sample(double t) const;  // holds `from` before t0 and `to` after
  double start() const { return t0_; }
  double end() const { return t0_ + duration_; }
  const Vec3& from() const { return from_; }
  const Vec3& to() const { return to_; }

 private:
  Vec3 from_{}, to_{};
  double t0_ = 0.0, duration_ = 1.0;
};

}  // namespace crane::controller
