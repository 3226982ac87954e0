// One rendering path for the comparison videos: the compensated crane solid,
// the uncompensated one as a translucent ghost in the same scene, the
// reference tip (where the unloaded crane's tip is) as a marker, a trail of
// each tip, labels with the live numbers and a live plot of tip z, all
// drawn by MuJoCo (mjr_render, mjr_overlay, mjr_figure) into its offscreen
// buffer and read back.
#pragma once

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "sim/model.h"

namespace crane::renders {

struct RenderSettings {
  int width = 640, height = 480;
  double fps = 30.0;
  bool best = false;  // shadows, reflections, 4x multisampling
};

struct TipTrack {
  std::string name;
  std::vector<double> x, z;  // per frame [m]
};

class ComparisonRenderer {
 public:
  // Takes its own copy of the model (the offscreen buffer is sized to the
  // frame); a GL context must be current. Throws RenderError.
  ComparisonRenderer(const mjModel* m, const RenderSettings& s, double view_x_max, double view_z_min,
                     double view_z_max);
  ~ComparisonRenderer();

  // For measuring what each quality setting costs (bench/render_bench.cc).
  void SetFeatures(bool shadows, bool reflections) {
    scn_.flags[mjRND_SHADOW] = shadows;
    scn_.flags[mjRND_REFLECTION] = reflections;
  }
  void SetSamples(const mjModel* m, int samples);

  // Frame k: the solid and the ghost crane at their joint positions, the
  // tracks up to frame k. rgb: width*height*3, bottom row first.
  void Render(int k, double time, const mjtNum* solid_qpos, const mjtNum* ghost_qpos, const TipTrack& solid,
              const TipTrack& ghost, const TipTrack& reference, std::vector<unsigned char>& rgb);

 private:
  void AddTrail(const TipTrack& t, int k, const float rgba[4]);

  mjModel* m_;
  mjData *solid_, *ghost_;
  std::unique_ptr<sim::Crane> crane_;
  RenderSettings s_;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
  mjvCamera cam_;
  mjvFigure fig_;
};

}  // namespace crane::renders
