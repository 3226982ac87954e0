#include "renders/comparison_renderer.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/errors.h"
#include "renders/gl_context.h"
#include "renders/ticks.h"

namespace crane::renders {
namespace {

// The runs' colours are the palette's (renders/palette.h): hues nothing else in the scene has, so a
// frame can be read back for them.
constexpr float kGhost[4] = {0.8f, 0.8f, 0.85f, 0.3f};      // translucent grey crane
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

// A viewport's figure of tip z minus the reference in mm: a fixed range on round ticks
// (renders/ticks.h), which mjr_figure spaces evenly, so each grid line is a round number.
void SetAxis(mjvFigure& f, int axis, const Ticks& t) {
  f.range[axis][0] = static_cast<float>(t.lo);
  f.range[axis][1] = static_cast<float>(t.hi);
  f.gridsize[axis] = t.Intervals() + 1;
  std::snprintf(axis ? f.yformat : f.xformat, sizeof(f.xformat), "%%.%df", t.Decimals());
}

void DefaultFigure(mjvFigure& f) {
  mjv_defaultFigure(&f);
  f.flg_extend = 0;  // the range is ours: round ticks
  f.figurergba[3] = 0.7f;
  std::snprintf(f.minwidth, sizeof(f.minwidth), "-0.00");  // tick labels' room: the same every frame
}

void SetLine(mjvFigure& f, int l, const TipTrack& t, int n) {
  f.linepnt[l] = n;
  f.linergb[l][0] = t.colour.r, f.linergb[l][1] = t.colour.g, f.linergb[l][2] = t.colour.b;
  std::snprintf(f.linename[l], sizeof(f.linename[l]), "%s", t.name.c_str());
}

}  // namespace

mjrRect PlotRect(int width, int height) {
  const mjrRect zoom = ZoomRect(width, height);
  return mjrRect{zoom.left, zoom.height, zoom.width, height * 6 / 20};
}

mjrRect ZoomRect(int width, int height) {
  const int w = width * 9 / 20;
  return mjrRect{width - w, 0, w, height * 5 / 20};
}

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
  // No sites: the MJCF's 30 mm tip site would sit, magnified, behind the close-up's markers.
  for (int g = 0; g < mjNGROUP; ++g) opt_.sitegroup[g] = 0;
  DefaultFigure(fig_);  // no x label: room for its legend; the time axis is labelled below it
  DefaultFigure(zoom_);
  zoom_.flg_legend = 0;  // its title names its one run
  std::snprintf(zoom_.xlabel, sizeof(zoom_.xlabel), "time [s]");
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
    scn_.geoms[scn_.ngeom].emission = 1.0f;  // at least its palette colour whatever the light
    scn_.geoms[scn_.ngeom++].category = mjCAT_DECOR;
  };
  const float ref_rgba[4] = {reference.colour.r, reference.colour.g, reference.colour.b, 1.0f};
  marker(reference, 1.8 * marker_r, kMarkerY + 0.15, ref_rgba);
  for (const auto& t : tips) marker(*t.track, marker_r, kMarkerY, t.rgba);
}

void ComparisonRenderer::Render(int k, double time, const mjtNum* solid_qpos, const mjtNum* ghost_qpos,
                                const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference,
                                std::vector<unsigned char>& rgb) {
  for (mjData* d : {solid_, ghost_}) {
    mju_copy(d->qpos, d == solid_ ? solid_qpos : ghost_qpos, m_->nq);
    crane_->PoseLinkages(m_, d);  // kinematics, and the drawn linkages placed
  }
  auto mark = [](const TipTrack& t) { return Marked{&t, {t.colour.r, t.colour.g, t.colour.b, 1.0f}}; };
  const Marked solid_m = mark(solid), ghost_m = mark(ghost);
  const mjrRect full{0, 0, s_.width, s_.height};
  // In mm, to the label's 0.1 mm: a residual in (-0.05, 0) reads +0.0, not -0.0.
  auto label_mm = [](double m) { return std::round(m * 1e4) / 10.0 + 0.0; };
  const double dz_solid = label_mm(solid.z[k] - reference.z[k]), dz_ghost = label_mm(ghost.z[k] - reference.z[k]);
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
    motion = fmt::format("\nmotion {:.1f}-{:.1f} s: max |dz| {:.1f} mm", s_.motion_from, s_.motion_to,
                         motion_most_ * 1000.0);
  }
  const std::string ref_left = reference.name + " tip", ref_right = reference.colour.name;
  if (s_.layout == Layout::kGhost) {
    Compose(cam_, solid_, ghost_, k, {ghost_m, solid_m}, reference, 0.05);
    mjr_render(full, &scn_, &con_);
    // Labels: time, runs, vertical tip error against the reference.
    const std::string left = fmt::format("time\n{} (solid){}\n{} (ghost)\n{}", solid.name, motion.empty() ? "" : "\n",
                                         ghost.name, ref_left);
    const std::string right = fmt::format("{:.2f} s\ndz {:+.1f} mm ({}){}\ndz {:+.1f} mm ({})\n{}", time, dz_solid,
                                          solid.colour.name, motion, dz_ghost, ghost.colour.name, ref_right);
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
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, left_r, fmt::format("{}\n{}", ghost.name, ref_left).c_str(),
                fmt::format("dz {:+.1f} mm ({})\n{}", dz_ghost, ghost.colour.name, ref_right).c_str(), &con_);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, right_r,
                fmt::format("time\n{}{}", solid.name, motion.empty() ? "" : "\n").c_str(),
                fmt::format("{:.2f} s\ndz {:+.1f} mm ({}){}", time, dz_solid, solid.colour.name, motion).c_str(),
                &con_);
  }
  if (s_.close_up) DrawCloseUp(k, solid, ghost, reference, {ghost_m, solid_m});
  DrawPlots(k, time, solid, ghost, reference);
  rgb.resize(static_cast<size_t>(s_.width) * s_.height * 3);
  mjr_readPixels(rgb.data(), nullptr, full, &con_);
}

void ComparisonRenderer::CullOutsideInset(double aspect) {
  // Shadows and reflections come from outside the view too: then everything stays.
  if (scn_.flags[mjRND_SHADOW] || scn_.flags[mjRND_REFLECTION]) return;
  const double cam_y = inset_cam_.lookat[1] - kInsetDistance;  // azimuth 90: the camera looks along +y
  const double tan_half = 0.5 * kInsetViewHeightM / kInsetDistance;
  int kept = 0;
  for (int i = 0; i < scn_.ngeom; ++i) {
    const mjvGeom& g = scn_.geoms[i];
    bool keep = g.objtype != mjOBJ_GEOM || g.objid < 0;  // markers, trails, tendons: few, and near the tips
    if (!keep && g.type != mjGEOM_PLANE) {  // the floor is 2.6 m below the column base, never in view
      const double r = m_->geom_rbound[g.objid], depth = g.pos[1] - cam_y;
      const double half_h = 1.1 * tan_half * depth, half_w = half_h * aspect;  // 10% to spare
      keep = depth + r > 0 && std::abs(g.pos[0] - inset_cam_.lookat[0]) <= half_w + r &&
             std::abs(g.pos[2] - inset_cam_.lookat[2]) <= half_h + r;
    }
    if (keep) scn_.geoms[kept++] = g;
  }
  scn_.ngeom = kept;
}

void ComparisonRenderer::DrawCloseUp(int k, const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference,
                                     const std::vector<Marked>& tips) {
  // Both runs (the compensated solid, the uncompensated as the ghost) square on, following the
  // middle of the two tips, at InsetPixelsPerMetre; a white border, a scale bar.
  const mjrRect inset = InsetRect(s_.width, s_.height);
  inset_cam_.lookat[0] = 0.5 * (solid.x[k] + ghost.x[k]);
  inset_cam_.lookat[1] = kMarkerY;  // the scale is exact in the markers' plane
  inset_cam_.lookat[2] = 0.5 * (solid.z[k] + ghost.z[k]);
  const float fovy = m_->vis.global.fovy;
  m_->vis.global.fovy = static_cast<float>(2.0 * std::atan(0.5 * kInsetViewHeightM / kInsetDistance) * 180.0 / M_PI);
  Compose(inset_cam_, solid_, ghost_, k, tips, reference, 0.004);
  m_->vis.global.fovy = fovy;
  CullOutsideInset(static_cast<double>(inset.width) / inset.height);
  const int border = std::max(1, s_.height / 240);
  mjr_rectangle(
      mjrRect{inset.left - border, inset.bottom - border, inset.width + 2 * border, inset.height + 2 * border},
      kInsetFrame[0], kInsetFrame[1], kInsetFrame[2], 1.0f);
  mjr_render(inset, &scn_, &con_);
  const double ppm = InsetPixelsPerMetre(s_.width, s_.height);
  const int bar = static_cast<int>(std::lround(kInsetScaleBarM * ppm)), pad = std::max(6, s_.height / 60);
  const mjrRect label{inset.left, inset.bottom, inset.width, inset.height};
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, label, fmt::format("{:.0f} mm", kInsetScaleBarM * 1000.0).c_str(),
              nullptr, &con_);
  mjr_rectangle(mjrRect{inset.left + pad, inset.bottom + 3 * pad + border, bar, std::max(2, border * 2)},
                kInsetFrame[0], kInsetFrame[1], kInsetFrame[2], 1.0f);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, label, "tip close-up", nullptr, &con_);
}

void ComparisonRenderer::DrawPlots(int k, double time, const TipTrack& solid, const TipTrack& ghost,
                                   const TipTrack& reference) {
  auto dz = [&](const TipTrack& t, int i) { return (t.z[i] - reference.z[i]) * 1000.0; };
  // Every run from the start: time on ticks over the whole run, tip z minus the reference over what is drawn.
  const TipTrack* tracks[3] = {&solid, &ghost, &reference};
  const int stride = std::max(1, (k + 1 + mjMAXLINEPNT - 2) / (mjMAXLINEPNT - 1));
  double lo = 0.0, hi = 0.0;
  for (int l = 0; l < 3; ++l) {
    int n = 0;
    for (int i = 0; i <= k && n < mjMAXLINEPNT; i += stride, ++n) {
      const double v = dz(*tracks[l], i);
      fig_.linedata[l][2 * n] = static_cast<float>(i / s_.fps);
      fig_.linedata[l][2 * n + 1] = static_cast<float>(v);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    SetLine(fig_, l, *tracks[l], n);
  }
  const double duration = std::max(1.0, (static_cast<double>(solid.z.size()) - 1.0) / s_.fps);
  SetAxis(fig_, 0, RoundTicks(0.0, duration, 5));
  SetAxis(fig_, 1, FigureYTicks(lo, hi));
  std::snprintf(fig_.title, sizeof(fig_.title), "tip z - %s [mm]", reference.name.c_str());
  mjr_figure(PlotRect(s_.width, s_.height), &fig_, &con_);

  // The solid run over the last kZoomSeconds (a window that steps by its tick), symmetric about the reference.
  const Ticks window = RoundTicks(0.0, kZoomSeconds, 5);
  const double from = std::max(0.0, std::ceil((time - kZoomSeconds) / window.step - 1e-9) * window.step);
  double most = kZoomHalfRangeMm;
  int n = 0;
  const int first = static_cast<int>(std::ceil(from * s_.fps - 1e-9));
  const int zstride = std::max(1, (k - first + mjMAXLINEPNT - 1) / mjMAXLINEPNT);
  // Once the motion's window has begun, its range is the motion's and after: the 2 s fade-in of the
  // static compensation (up to 28 mm on the lab path) runs off its edge rather than hiding the rest.
  const bool in_motion = std::isfinite(s_.motion_from) && time >= s_.motion_from;
  for (int i = first; i <= k && n < mjMAXLINEPNT; i += zstride, ++n) {
    zoom_.linedata[0][2 * n] = static_cast<float>(i / s_.fps);
    zoom_.linedata[0][2 * n + 1] = static_cast<float>(dz(solid, i));
    if (!in_motion || i / s_.fps >= s_.motion_from) most = std::max(most, std::abs(dz(solid, i)));
  }
  SetLine(zoom_, 0, solid, n);
  zoom_.linedata[1][0] = static_cast<float>(from), zoom_.linedata[1][1] = 0.0f;  // the reference: 0
  zoom_.linedata[1][2] = static_cast<float>(from + kZoomSeconds), zoom_.linedata[1][3] = 0.0f;
  SetLine(zoom_, 1, reference, 2);
  SetAxis(zoom_, 0, Ticks{from, from + kZoomSeconds, window.step});
  SetAxis(zoom_, 1, FigureYTicks(-most, most, 2));  // three labels fit its height
  std::snprintf(zoom_.title, sizeof(zoom_.title), "%s, last %.0f s [mm]", solid.name.c_str(), kZoomSeconds);
  mjr_figure(ZoomRect(s_.width, s_.height), &zoom_, &con_);
}

}  // namespace crane::renders
