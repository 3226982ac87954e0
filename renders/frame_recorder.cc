#include "renders/frame_recorder.h"

#include <cmath>

namespace crane::renders {

void FrameRecorder::operator()(const mjModel* m, const mjData* d) {
  const int nq = m->nq;
  const double t = d->time;
  // Frames whose time falls in (prev_time_, t]; the very first state gives frame 0.
  for (;;) {
    const long k = static_cast<long>(frames_.size());
    const double tf = k / fps_;
    if (tf > t + 1e-9) break;
    Frame f;
    f.time = tf;
    f.qpos.assign(d->qpos, d->qpos + nq);
    if (prev_time_ >= 0.0 && tf < t - 1e-12) {
      const double w = (tf - prev_time_) / (t - prev_time_);
      for (int i = 0; i < nq; ++i) f.qpos[i] = prev_qpos_[i] + w * (d->qpos[i] - prev_qpos_[i]);
    }
    frames_.push_back(std::move(f));
  }
  prev_time_ = t;
  prev_qpos_.assign(d->qpos, d->qpos + nq);
}

}  // namespace crane::renders
