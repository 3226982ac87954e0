#include "studies/hydraulic_analysis.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "controller/kinematics/paper_paths.h"
#include "controller/paper_parameters.h"
#include "sim/analysis.h"

namespace crane::studies {

using namespace crane::sim;  // the plant
namespace {


// At rest at x, held by the hydraulics.
void Rest(const mjModel* m, mjData* d, const CraneModel& c, const kinematics::CylinderPositions& x) {
  SolveStatic(m, d, c, x);
  HoldWithActuators(m, d, c);
  mj_forward(m, d);
}

int StageQpos(const mjModel* m, const CraneModel& c, int stage) {
  return m->jnt_qposadr[m->actuator_trnid[2 * c.actuators()[2 + stage]]];
}

}  // namespace

PaperVelocity PaperFeedforwardVelocity(int circuit) {
  return {1.0 / controller::kFeedforwardOut[circuit], 1.0 / controller::kFeedforwardIn[circuit]};
}

double SteadyVelocity(const mjModel* m, mjData* d, const CraneModel& c, int circuit, double u,
                      const kinematics::CylinderPositions& x, double t_from, double t_to) {
  Rest(m, d, c, x);
  const double t0 = d->time;
  const auto& acts = c.actuators();
  if (circuit < 2) {
    d->ctrl[acts[circuit]] = u;
  } else {
    for (int i = 2; i < 6; ++i) d->ctrl[acts[i]] = u;
  }
  while (d->time - t0 < t_from - 1e-9) mj_step(m, d);
  mj_forward(m, d);
  const double x0 = c.Reading(m, d, circuit).position, ta = d->time;
  while (d->time - t0 < t_to - 1e-9) mj_step(m, d);
  mj_forward(m, d);
  return (c.Reading(m, d, circuit).position - x0) / (d->time - ta);
}

std::vector<FeedforwardCheck> MeasureFeedforward(const mjModel* m, mjData* d, const CraneModel& c) {
  const auto& g = c.geometry();
  const auto start = controller::kLabPathStart;
  const double retracted = g.telescope_retracted;
  const double stages12 = retracted + g.telescope_strokes[0] + g.telescope_strokes[1];
  struct Case {
    const char* name;
    int circuit;
    double u;
    kinematics::CylinderPositions x;
  };
  const Case cases[] = {
      {"main", 0, 1.0, start},
      {"main", 0, -1.0, start},
      {"knuckle", 1, 1.0, start},
      {"knuckle", 1, -1.0, start},
      {"telescope stages 1-2", 2, 1.0, {start.x_m, start.x_k, retracted}},
      {"telescope stages 1-2", 2, -1.0, {start.x_m, start.x_k, stages12}},
      {"telescope stages 3-4", 2, 1.0, {start.x_m, start.x_k, stages12}},
      {"telescope stages 3-4", 2, -1.0, {start.x_m, start.x_k, g.TelescopeMax()}},
  };
  std::vector<FeedforwardCheck> out;
  for (const auto& k : cases) {
    const double v = std::abs(SteadyVelocity(m, d, c, k.circuit, k.u, k.x));
    const auto paper = PaperFeedforwardVelocity(k.circuit);
    const double p = k.u > 0 ? paper.out : paper.in;
    out.push_back({k.name, k.circuit, k.u, v, p, 100.0 * (v - p) / p});
  }
  return out;
}

TelescopeMotion MeasureTelescopeSequence(const mjModel* m, mjData* d, const CraneModel& c, double u, double t_max) {
  const auto& g = c.geometry();
  const auto start = controller::kLabPathStart;
  Rest(m, d, c, {start.x_m, start.x_k, u > 0 ? g.telescope_retracted : g.TelescopeMax()});
  TelescopeMotion r;
  r.start_s.fill(NAN);
  r.end_s.fill(NAN);
  std::array<double, 4> s0{};
  for (int i = 0; i < 4; ++i) s0[i] = d->qpos[StageQpos(m, c, i)];
  const double t0 = d->time;
  for (int i = 2; i < 6; ++i) d->ctrl[c.actuators()[i]] = u;
  mj_forward(m, d);
  const double x0 = c.Reading(m, d, 2).position;
  const double x_far = u > 0 ? g.TelescopeMax() : g.telescope_retracted;
  double t_leave = NAN, t_arrive = NAN;
  while (d->time - t0 < t_max) {
    mj_step(m, d);
    const double x = c.Reading(m, d, 2).position;  // as the step left it (the sensor's reading)
    if (std::isnan(t_leave) && std::abs(x - x0) > 0.01) t_leave = d->time;
    if (std::isnan(t_arrive) && std::abs(x - x_far) < 0.01) t_arrive = d->time;
    bool all_done = !std::isnan(t_arrive);
    for (int i = 0; i < 4; ++i) {
      const double s = d->qpos[StageQpos(m, c, i)];
      const double far = u > 0 ? g.telescope_strokes[i] : 0.0;
      if (std::isnan(r.start_s[i]) && std::abs(s - s0[i]) > 0.01) r.start_s[i] = d->time - t0;
      if (std::isnan(r.end_s[i]) && std::abs(s - far) < 0.01) r.end_s[i] = d->time - t0;
      all_done = all_done && !std::isnan(r.end_s[i]);
    }
    if (all_done) break;
  }
  std::array<int, 4> idx{0, 1, 2, 3};
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    const double ta = std::isnan(r.start_s[a]) ? INFINITY : r.start_s[a];
    const double tb = std::isnan(r.start_s[b]) ? INFINITY : r.start_s[b];
    return ta < tb;
  });
  for (int i = 0; i < 4; ++i) r.order[i] = idx[i] + 1;
  if (!std::isnan(t_arrive)) r.stroke_mean_m_s = (std::abs(x_far - x0) - 0.02) / (t_arrive - t_leave);
  return r;
}

}  // namespace crane::studies
