#include "renders/comparison_renderer.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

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

}  // namespace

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
  crane_ = std::make_unique<sim::Crane>(m_);
  mjv_defaultScene(&scn_);
  mjr_defaultContext(&con_);
  mjv_defaultOption(&opt_);
  mjv_defaultFreeCamera(m_, &cam_);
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
  // Side view of the xz-plane, framing the column, the tip's range and the payload.
  const double aspect = double(s.width) / s.height;
  const double half_h = std::tan(m_->vis.global.fovy * M_PI / 360.0), half_w = half_h * aspect;
  const double x0 = -1.0, x1 = view_x_max + 1.0, z0 = view_z_min - 0.5, z1 = view_z_max + 1.0;
  cam_.type = mjCAMERA_FREE;
  cam_.lookat[0] = 0.5 * (x0 + x1);
  cam_.lookat[1] = 0.0;
  cam_.lookat[2] = 0.5 * (z0 + z1) - 0.1 * (z1 - z0);  // room for the plot below
  cam_.distance = 1.15 * std::max(0.5 * (x1 - x0) / half_w, 0.7 * (z1 - z0) / half_h);
  cam_.azimuth = 90.0;
  cam_.elevation = -4.0;
  mjv_defaultFigure(&fig_);
  fig_.flg_extend = 1;
  fig_.gridsize[0] = 5;
  fig_.gridsize[1] = 3;
  fig_.figurergba[3] = 0.7f;
  std::snprintf(fig_.title, sizeof(fig_.title), "tip z [m]");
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

void ComparisonRenderer::Render(int k, double time, const mjtNum* solid_qpos, const mjtNum* ghost_qpos,
                                const TipTrack& solid, const TipTrack& ghost, const TipTrack& reference,
                                std::vector<unsigned char>& rgb) {
  for (mjData* d : {solid_, ghost_}) {
    mju_copy(d->qpos, d == solid_ ? solid_qpos : ghost_qpos, m_->nq);
    crane_->PoseLinkages(m_, d);  // kinematics, and the drawn linkages placed
  }
  mjv_updateScene(m_, solid_, &opt_, nullptr, &cam_, mjCAT_ALL, &scn_);
  const int first = scn_.ngeom;
  mjv_addGeoms(m_, ghost_, &opt_, nullptr, mjCAT_DYNAMIC, &scn_);
  for (int i = first; i < scn_.ngeom; ++i)
    for (int c = 0; c < 4; ++c) scn_.geoms[i].rgba[c] = kGhost[c];
  AddTrail(ghost, k, kGhostTrail);
  AddTrail(solid, k, kSolidTrail);
  // Markers: each tip, and the reference.
  const TipTrack* marked[3] = {&reference, &solid, &ghost};
  const float* colors_m[3] = {kReference, kSolidTrail, kGhostTrail};
  for (int i = 0; i < 3 && scn_.ngeom < scn_.maxgeom; ++i) {
    const mjtNum r = i == 0 ? 0.09 : 0.05;
    // All in front of the crane, the tips nearer the camera than the
    // reference: a tip on the reference shows inside a green ring.
    const mjtNum size[3] = {r, r, r}, pos[3] = {marked[i]->x[k], i == 0 ? -0.4 : -0.55, marked[i]->z[k]};
    mjv_initGeom(scn_.geoms + scn_.ngeom, mjGEOM_SPHERE, size, pos, nullptr, colors_m[i]);
    scn_.geoms[scn_.ngeom].emission = 0.6f;  // keeps its color whatever the light
    scn_.geoms[scn_.ngeom++].category = mjCAT_DECOR;
  }
  const mjrRect full{0, 0, s_.width, s_.height};
  mjr_render(full, &scn_, &con_);

  // Labels: time, runs, vertical tip error against the reference.
  const std::string left = fmt::format("time\n{} (solid)\n{} (ghost)\nreference tip", solid.name, ghost.name);
  const std::string right = fmt::format("{:.2f} s\ndz {:+.1f} mm (magenta)\ndz {:+.1f} mm (cyan)\ngreen", time,
                                        (solid.z[k] - reference.z[k]) * 1000.0, (ghost.z[k] - reference.z[k]) * 1000.0);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, full, left.c_str(), right.c_str(), &con_);

  // Live plot of tip z for both runs and the reference.
  const TipTrack* tracks[3] = {&solid, &ghost, &reference};
  const float colors[3][3] = {{kSolidTrail[0], kSolidTrail[1], kSolidTrail[2]},
                              {kGhostTrail[0], kGhostTrail[1], kGhostTrail[2]},
                              {kReference[0], kReference[1], kReference[2]}};
  const int stride = std::max(1, (k + 1 + mjMAXLINEPNT - 2) / (mjMAXLINEPNT - 1));
  for (int l = 0; l < 3; ++l) {
    int n = 0;
    for (int i = 0; i <= k && n < mjMAXLINEPNT; i += stride, ++n) {
      fig_.linedata[l][2 * n] = static_cast<float>(i / s_.fps);
      fig_.linedata[l][2 * n + 1] = static_cast<float>(tracks[l]->z[i]);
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
