#include "renders/comparison_renderer.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/errors.h"
#include "renders/gl_context.h"

namespace crane::renders {
namespace {

// Colors nothing else in the scene has, so a frame can be read back for them.
constexpr float kGhost[4] = {0.8f, 0.8f, 0.85f, 0.3f};      // translucent grey crane
constexpr float kSolidTrail[4] = {1.0f, 0.0f, 1.0f, 1.0f};  // magenta: compensated tip
constexpr float kGhostTrail[4] = {0.0f, 1.0f, 1.0f, 1.0f};  // cyan: uncompensated tip
constexpr float kReference[4] = {0.1f, 0.9f, 0.2f, 1.0f};   // green: the unloaded tip
constexpr double kTrailSeconds = 10.0;  // how far back a trail reaches [s]
constexpr int kTrailSegments = 100;
constexpr double kMarkerY = -0.55;  // the tips' markers, in front of the crane (the reference's 0.15 m behind)
// The inset's camera: this far from the markers' plane, with the vertical
// field of view that spans kInsetViewHeightM there (0.46 deg): the crane
// itself, 0.55 m further, is drawn 2.7% smaller.
constexpr double kInsetDistance = 20.0;
constexpr float kInsetFrame[4] = {1.0f, 1.0f, 1.0f, 1.0f};  // the inset's border and scale bar

// A side view of the xz-plane for a viewport of this aspect, framing the
// column, the tip's range and the payload.
mjvCamera SideView(const mjModel* m, double aspect, double view_x_max, double view_z_min, double view_z_max) {
  mjvCamera cam;
  mjv_defaultFreeCamera(m, &cam);
  const double half_h = std::tan(m->vis.global.fovy * M_PI / 360.0), half_w = half_h * aspect;
  const double x0 = -1.0, x1 = view_x_max + 1.0, z0 = view_z_min - 0.5, z1 = view_z_max + 1.0;
  cam.type = mjCAMERA_FREE;
  cam.orthographic = 0;
  cam.lookat[0] = 0.5 * (x0 + x1);
  cam.lookat[1] = 0.0;
  cam.lookat[2] = 0.5 * (z0 + z1) - 0.1 * (z1 - z0);  // room for the plot below
  cam.distance = 1.15 * std::max(0.5 * (x1 - x0) / half_w, 0.7 * (z1 - z0) / half_h);
  cam.azimuth = 90.0;
  cam.elevation = -4.0;
  return cam;
}

}  // namespace

Layout ParseLayout(const std::string& text) {
  if (text == "ghost") return Layout::kGhost;
  if (text == "side-by-side") return Layout::kSideBySide;
  throw InputError("--layout " + text + ": must be ghost or side-by-side");
}

const char* LayoutName(Layout l) { return l == Layout::kGhost ? "ghost" : "side-by-side"; }

mjrRect InsetRect(int width, int height) {
  // Bottom left, over the pedestal: the tips are top right, the labels top
  // left, the plot bottom right.
  const int w = width * 2 / 5, h = height * 2 / 5, margin = std::max(4, height / 60);
  return mjrRect{margin, margin, w, h};
}

double InsetPixelsPerMetre(int width, int height) { return InsetRect(width, height).height / kInsetViewHeightM; }

ComparisonRenderer::ComparisonRenderer(const mjModel* m, const RenderSettings& s, double view_x_max,
                                       double view_z_min, double view_z_max)
    : m_(mj_copyModel(nullptr, m)), s_(s) {
  if (!m_) throw RenderError("cannot copy the model for rendering");
  m_->vis.global.offwidth = s.width;
  m_->vis.global.offheight = s.height;
  m_->vis.quality.offsamples = s.best ? 4 : 0;
  m_->vis.quality.shadowsize = s.best ? 2048 : 512;
  solid_ = mj_makeData(m_);
  ghost_ = mj_makeData(m_);
  crane_ = std::make_unique<sim::CraneModel>(m_);
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  mjv_defaultOption(&opt_);
  mjv_makeScene(m_, &scn_, 4000);
  mjr_makeContext(m_, &con_, mjFONTSCALE_100);
  if (con_.offWidth < s.width || con_.offHeight < s.height) {
    throw RenderError(fmt::format("the offscreen buffer is {}x{}, smaller than {}x{}", con_.offWidth, con_.offHeight,
                                  s.width, s.height));
  }
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) throw RenderError("MuJoCo could not select its offscreen buffer");
  scn_.flags[mjRND_SHADOW] = s.best;
  scn_.flags[mjRND_REFLECTION] = s.best;
  scn_.flags[mjRND_SKYBOX] = 0;
  // Side view of the xz-plane: the whole frame, or each half of it.
  const double aspect = (s.layout == Layout::kGhost ? double(s.width) : 0.5 * s.width) / s.height;
  cam_ = SideView(m_, aspect, view_x_max, view_z_min, view_z_max);
  // The inset: square on to the xz-plane, from kInsetDistance with a narrow
  // field of view (the model's free-camera fovy, set while its scene is built).
  mjv_defaultFreeCamera(m_, &inset_cam_);
  inset_cam_.type = mjCAMERA_FREE;
  inset_cam_.orthographic = 0;
  inset_cam_.distance = kInsetDistance;
  inset_cam_.azimuth = 90.0;
  inset_cam_.elevation = 0.0;
  mjv_defaultFigure(&fig_);
  fig_.flg_extend = 1;
  fig_.gridsize[0] = 5;
  fig_.gridsize[1] = 3;
  fig_.figurergba[3] = 0.7f;
  std::snprintf(fig_.title, sizeof(fig_.title), "tip z - reference [mm]");
  std::snprintf(fig_.xlabel, sizeof(fig_.xlabel), "time [s]");
}

void ComparisonRenderer::SetSamples(const mjModel*, int samples) {
  mjr_freeContext(&con_);
  m_->vis.quality.offsamples = samples;
  mjr_defaultContext(&con_);
  mjr_makeContext(m_, &con_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
}

ComparisonRenderer::~ComparisonRenderer() {
  mjr_freeContext(&con_);
  mjv_freeScene(&scn_);
  mj_deleteData(solid_);
  mj_deleteData(ghost_);
  mj_deleteModel(m_);
}

void ComparisonRenderer::AddTrail(const TipTrack& t, int k, const float rgba[4]) {
  const int from = std::max(0, k - static_cast<int>(kTrailSeconds * s_.fps));
  const int step = std::max(1, (k - from) / kTrailSegments);
  for (int i = from; i + step <= k && scn_.ngeom < scn_.maxgeom; i += step) {
    mjvGeom* g = scn_.geoms + scn_.ngeom;
    mjv_initGeom(g, mjGEOM_LINE, nullptr, nullptr, nullptr, rgba);
    const mjtNum a[3] = {t.x[i], -0.3, t.z[i]}, b[3] = {t.x[i + step], -0.3, t.z[i + step]};
    mjv_connector(g, mjGEOM_LINE, 3.0, a, b);
    g->category = mjCAT_DECOR;
    ++scn_.ngeom;
  }
}

void ComparisonRenderer::Compose(const mjvCamera& cam, mjData* solid_d, mjData* ghost_d, int k,
                                 const std::vector<Marked>& tips, const TipTrack& reference, double marker_r) {
  mjv_updateScene(m_, solid_d, &opt_, nullptr, const_cast<mjvCamera*>(&cam), mjCAT_ALL, &scn_);
  if (ghost_d) {
    const int first = scn_.ngeom;
    mjv_addGeoms(m_, ghost_d, &opt_, nullptr, mjCAT_DYNAMIC, &scn_);
    for (int i = first; i < scn_.ngeom; ++i)
      for (int c = 0; c < 4; ++c) scn_.geoms[i].rgba[c] = kGhost[c];
  }
  for (const auto& t : tips) AddTrail(*t.track, k, t.rgba);
  // Markers: the reference, then each tip. All in front of the crane, the
  // tips nearer the camera than the reference: a tip on the reference shows
  // inside a green ring.
  auto marker = [&](const TipTrack& t, double r, double y, const float* rgba) {
    if (scn_.ngeom >= scn_.maxgeom) return;
    const mjtNum size[3] = {r, r, r}, pos[3] = {t.x[k], y, t.z[k]};
    mjv_initGeom(scn_.geoms + scn_.ngeom, mjGEOM_SPHERE, size, pos, nullptr, rgba);
    scn_.geoms[scn_.ngeom].emission = 0.6f;  // keeps its color whatever the light
    scn_.geoms[scn_.ngeom++].category = mjCAT_DECOR;
  };
  marker(reference, 1.8 * marker_r, kMarkerY + 0.15, kReference);
  for (const auto& t : tips) marker(*t.track, marker_r, kMarkerY, t.rgba);
}

void ComparisonRenderer::Render(int k, double time, const mjtNum* solid_qpos, const mjtNum* ghost_qpos,
                                const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference,
                                std::vector<unsigned char>& rgb) {
  for (mjData* d : {solid_, ghost_}) {
    mju_copy(d->qpos, d == solid_ ? solid_qpos : ghost_qpos, m_->nq);
    crane_->PoseLinkages(m_, d);  // kinematics, and the drawn linkages placed
  }
  const Marked solid_m{&solid, kSolidTrail}, ghost_m{&ghost, kGhostTrail};
  const mjrRect full{0, 0, s_.width, s_.height};
  const double dz_solid = (solid.z[k] - reference.z[k]) * 1000.0, dz_ghost = (ghost.z[k] - reference.z[k]) * 1000.0;
  // The motion's largest |dz| so far (the summary's motion metric is the exact one, on every sample).
  std::string motion;
  if (std::isfinite(s_.motion_from) && s_.motion_to > s_.motion_from && time >= s_.motion_from) {
    if (k < motion_frames_) motion_frames_ = 0, motion_most_ = 0.0;  // frames out of order: from the start
    for (; motion_frames_ <= k; ++motion_frames_) {  // the frames not yet seen, once each
      const double t = motion_frames_ / s_.fps;
      if (t >= s_.motion_from && t <= s_.motion_to) {
        motion_most_ = std::max(motion_most_, std::abs(solid.z[motion_frames_] - reference.z[motion_frames_]));
      }
    }
    motion = fmt::format("\nmotion {:.1f}-{:.1f} s: max |dz| {:.1f} mm", s_.motion_from, s_.motion_to, motion_most_ * 1000.0);
  }
  if (s_.layout == Layout::kGhost) {
    Compose(cam_, solid_, ghost_, k, {ghost_m, solid_m}, reference, 0.05);
    mjr_render(full, &scn_, &con_);
    // Labels: time, runs, vertical tip error against the reference.
    const std::string left = fmt::format("time\n{} (solid){}\n{} (ghost)\nreference tip", solid.name,
                                         motion.empty() ? "" : "\n", ghost.name);
    const std::string right =
        fmt::format("{:.2f} s\ndz {:+.1f} mm (magenta){}\ndz {:+.1f} mm (cyan)\ngreen", time, dz_solid, motion, dz_ghost);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, full, left.c_str(), right.c_str(), &con_);
  } else {
    // The uncompensated run left, the compensated right, each on its own.
    const int half = s_.width / 2;
    const mjrRect left_r{0, 0, half, s_.height}, right_r{half, 0, s_.width - half, s_.height};
    // Each half frames the crane at half the scale: markers twice the size.
    Compose(cam_, ghost_, nullptr, k, {ghost_m}, reference, 0.1);
    mjr_render(left_r, &scn_, &con_);
    Compose(cam_, solid_, nullptr, k, {solid_m}, reference, 0.1);
    mjr_render(right_r, &scn_, &con_);
    mjr_rectangle(mjrRect{half - 1, 0, 2, s_.height}, kInsetFrame[0], kInsetFrame[1], kInsetFrame[2], 1.0f);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, left_r, fmt::format("{}\nreference tip", ghost.name).c_str(),
                fmt::format("dz {:+.1f} mm (cyan)\ngreen", dz_ghost).c_str(), &con_);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, right_r, fmt::format("time\n{}{}", solid.name, motion.empty() ? "" : "\n").c_str(),
                fmt::format("{:.2f} s\ndz {:+.1f} mm (magenta){}", time, dz_solid, motion).c_str(), &con_);
  }

  // The inset: both runs (the compensated solid, the uncompensated as the
  // ghost) square on, following the middle of the two tips, at
  // InsetPixelsPerMetre; a white border, a scale bar.
  const mjrRect inset = InsetRect(s_.width, s_.height);
  inset_cam_.lookat[0] = 0.5 * (solid.x[k] + ghost.x[k]);
  inset_cam_.lookat[1] = kMarkerY;  // the scale is exact in the markers' plane
  inset_cam_.lookat[2] = 0.5 * (solid.z[k] + ghost.z[k]);
  const float fovy = m_->vis.global.fovy;
  m_->vis.global.fovy = static_cast<float>(2.0 * std::atan(0.5 * kInsetViewHeightM / kInsetDistance) * 180.0 / M_PI);
  Compose(inset_cam_, solid_, ghost_, k, {ghost_m, solid_m}, reference, 0.004);
  m_->vis.global.fovy = fovy;
  const int border = std::max(1, s_.height / 240);
  mjr_rectangle(mjrRect{inset.left - border, inset.bottom - border, inset.width + 2 * border, inset.height + 2 * border},
                kInsetFrame[0], kInsetFrame[1], kInsetFrame[2], 1.0f);
  mjr_render(inset, &scn_, &con_);
  const double ppm = InsetPixelsPerMetre(s_.width, s_.height);
  const int bar = static_cast<int>(std::lround(kInsetScaleBarM * ppm)), pad = std::max(6, s_.height / 60);
  const mjrRect label{inset.left, inset.bottom, inset.width, inset.height};
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, label, fmt::format("{:.0f} mm", kInsetScaleBarM * 1000.0).c_str(),
              nullptr, &con_);
  mjr_rectangle(mjrRect{inset.left + pad, inset.bottom + 3 * pad + border, bar, std::max(2, border * 2)}, kInsetFrame[0],
                kInsetFrame[1], kInsetFrame[2], 1.0f);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, label, "tip close-up", nullptr, &con_);

  // Live plot of each run's tip z minus the reference, in mm.
  const TipTrack* tracks[3] = {&solid, &ghost, &reference};
  const float colors[3][3] = {{kSolidTrail[0], kSolidTrail[1], kSolidTrail[2]},
                              {kGhostTrail[0], kGhostTrail[1], kGhostTrail[2]},
                              {kReference[0], kReference[1], kReference[2]}};
  const int stride = std::max(1, (k + 1 + mjMAXLINEPNT - 2) / (mjMAXLINEPNT - 1));
  for (int l = 0; l < 3; ++l) {
    int n = 0;
    for (int i = 0; i <= k && n < mjMAXLINEPNT; i += stride, ++n) {
      fig_.linedata[l][2 * n] = static_cast<float>(i / s_.fps);
      fig_.linedata[l][2 * n + 1] = static_cast<float>((tracks[l]->z[i] - reference.z[i]) * 1000.0);
    }
    fig_.linepnt[l] = n;
    for (int c = 0; c < 3; ++c) fig_.linergb[l][c] = colors[l][c];
    std::snprintf(fig_.linename[l], sizeof(fig_.linename[l]), "%s", tracks[l]->name.c_str());
  }
  const int fw = s_.width * 9 / 20, fh = s_.height * 7 / 20;
  mjr_figure(mjrRect{s_.width - fw, 0, fw, fh}, &fig_, &con_);

  rgb.resize(static_cast<size_t>(s_.width) * s_.height * 3);
  mjr_readPixels(rgb.data(), nullptr, full, &con_);
}

}  // namespace crane::renders
