// Records a run's state at exactly t = k / fps: between the two physics steps
// that bracket a frame time the joint positions are interpolated linearly
// (hinges and slides only in the crane, so this is exact to the step's
// first order). Passive: it reads mjData and never writes it.
#pragma once

#include <mujoco/mujoco.h>

#include <vector>

namespace crane::renders {

struct Frame {
  double time = 0.0;          // k / fps [s]
  std::vector<mjtNum> qpos;   // interpolated
};

class FrameRecorder {
 public:
  explicit FrameRecorder(double fps) : fps_(fps) {}
  void operator()(const mjModel* m, const mjData* d);
  const std::vector<Frame>& frames() const { return frames_; }

 private:
  double fps_;
  double prev_time_ = -1.0;
  std::vector<mjtNum> prev_qpos_;
  std::vector<Frame> frames_;
};

}  // namespace crane::renders
