// One rendering path for the comparison videos: the compensated crane solid,
// the uncompensated one as a translucent ghost in the same scene (layout
// ghost) or the two runs in two halves of the frame (layout side-by-side),
// the reference tip (where the unloaded crane's tip is) as a marker, a trail
// of each tip, labels with the live numbers, a live plot of each run's tip z
// minus the reference in mm, and an inset: a close-up that
// follows the tips with both runs in it, at a fixed scale with a scale bar.
// Each run in its part's name and colour (renders/palette.h). All drawn by
// MuJoCo (mjr_render, mjr_overlay, mjr_figure, mjr_rectangle) into its
// offscreen buffer and read back.
#pragma once

#include <mujoco/mujoco.h>

#include <cmath>
#include <string>
#include <vector>

#include "renders/palette.h"
#include "sim/model.h"

namespace crane::renders {

// ghost: both runs in one scene, the uncompensated as a translucent ghost;
// side-by-side: the uncompensated run left, the compensated right.
enum class Layout { kGhost, kSideBySide };

// "ghost" or "side-by-side"; anything else an InputError naming --layout.
Layout ParseLayout(const std::string& text);
const char* LayoutName(Layout l);

struct RenderSettings {
  int width = 640, height = 480;
  double fps = 30.0;
  bool best = false;  // shadows, reflections, 4x multisampling
  Layout layout = Layout::kGhost;
  // The motion's window [s] (studies::MotionWindow): the labels show the solid run's largest
  // |dz| in it so far. NaN: none.
  double motion_from = NAN, motion_to = NAN;
  bool close_up = true;  // the tips' close-up, bottom left (render --no-close-up: without)
};

// The close-up of the tips (bottom left of every frame): its viewport in GL
// coordinates (origin bottom left) and its scale in the plane of the tips'
// markers: the viewport's height in pixels over kInsetViewHeightM (a camera
// 20 m away with a 0.46 degree field of view, following the middle of the
// two tips; the crane behind the markers is drawn 2.7% smaller).
constexpr double kInsetViewHeightM = 0.16;   // 1200 px/m at 480 rows: 57 mm = 68 px
constexpr double kInsetScaleBarM = 0.05;     // the scale bar's length
mjrRect InsetRect(int width, int height);
double InsetPixelsPerMetre(int width, int height);

struct TipTrack {
  std::string name;  // its label (RunLabel), or what the reference is
  Colour colour;     // its part's (PartColour), or kStartColour
  std::vector<double> x, z;  // per frame [m]
};

// The live plots bottom right: every run's tip z minus the reference over the
// run so far, and below it the solid run alone over the last kZoomSeconds,
// its range symmetric about the reference and no narrower than
// kZoomHalfRangeMm (the lab path's 0.5 mm residual, invisible on the upper
// plot's 150 mm, fills half of it).
constexpr double kZoomSeconds = 10.0;
constexpr double kZoomHalfRangeMm = 0.5;
mjrRect PlotRect(int width, int height);
mjrRect ZoomRect(int width, int height);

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
  // With or without the tips' close-up from the next frame on (bench/render_bench.cc: its cost).
  void SetCloseUp(bool on) { s_.close_up = on; }

  // Frame k: the solid and the ghost crane at their joint positions, the
  // tracks up to frame k. rgb: width*height*3, bottom row first.
  void Render(int k, double time, const mjtNum* solid_qpos, const mjtNum* ghost_qpos, const TipTrack& solid,
              const TipTrack& ghost, const TipTrack& reference, std::vector<unsigned char>& rgb);

 private:
  struct Marked {
    const TipTrack* track;
    float rgba[4];
  };
  // The scene from `cam`: `solid_d` drawn as it is, `ghost_d` (if any) as the
  // translucent ghost, each marked tip's trail and marker, the reference's
  // marker (radius 1.8 r, behind the tips).
  void Compose(const mjvCamera& cam, mjData* solid_d, mjData* ghost_d, int k, const std::vector<Marked>& tips,
               const TipTrack& reference, double marker_r);
  void AddTrail(const TipTrack& t, int k, const float rgba[4]);
  // Drops the model's geoms the close-up cannot see (its view is 0.2 m wide): what it costs is
  // mostly the geometry llvmpipe transforms, not its pixels.
  void CullOutsideInset(double aspect);
  void DrawCloseUp(int k, const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference,
                   const std::vector<Marked>& tips);
  void DrawPlots(int k, double time, const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference);

  mjModel* m_;
  mjData *solid_, *ghost_;
  std::unique_ptr<sim::CraneModel> crane_;
  RenderSettings s_;
  mjvScene scn_;
  mjrContext con_;
  mjvOption opt_;
  mjvCamera cam_, inset_cam_;
  mjvFigure fig_, zoom_;
  int motion_frames_ = 0;     // frames the motion's running max has seen
  double motion_most_ = 0.0;  // the solid run's largest |dz| in the motion window over them [m]
};

}  // namespace crane::renders
