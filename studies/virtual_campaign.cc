#include "studies/virtual_campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "controller/deflection_controller.h"
#include "core/parallel.h"
#include "sim/analysis.h"
#include "sim/model.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"
#include "controller/io/control_period.h"

namespace crane::studies {

using namespace crane::sim;  // the plant
namespace {

double Halton(int index, int base) {
  double f = 1.0, r = 0.0;
  for (int i = index; i > 0; i /= base) {
    f /= base;
    r += f * (i % base);
  }
  return r;
}

kinematics::CylinderPositions HaltonPose(const CampaignOptions& o, int index) {
  return {o.lo.x_m + (o.hi.x_m - o.lo.x_m) * Halton(index, 2), o.lo.x_k + (o.hi.x_k - o.lo.x_k) * Halton(index, 3),
          o.lo.x_t + (o.hi.x_t - o.lo.x_t) * Halton(index, 5)};
}

// One noise stream per pose and instrument, keyed by the pose's Halton index
// (counter-based: independent of the order the workers take the poses in).
std::uint64_t StreamSeed(std::uint64_t seed, int index, int instrument) {
  return SplitMix64(SplitMix64(seed) + 2 * static_cast<std::uint64_t>(index) + static_cast<std::uint64_t>(instrument));
}

// The mean of a reading's samples: transducers as the log sees them, tracker.
struct Mean {
  double x[3] = {0, 0, 0}, p_a = 0, p_b = 0, tip_x = 0, tip_z = 0;
  int n = 0;
  void Add(const controller::CraneState& s, const kinematics::TipPosition& tip) {
    for (int i = 0; i < 3; ++i) x[i] += s.position[i];
    p_a += s.p_a[0];
    p_b += s.p_b[0];
    tip_x += tip.x;
    tip_z += tip.z;
    ++n;
  }
  controller::Measurement Row(int point, double payload) const {
    controller::Measurement r;
    r.point = point;
    r.payload_kg = payload;
    r.x_m = x[0] / n;
    r.x_k = x[1] / n;
    r.x_t = x[2] / n;
    r.tip_x = tip_x / n;
    r.tip_z = tip_z / n;
    r.p_a_main = p_a / n;
    r.p_b_main = p_b / n;
    return r;
  }
};

int Samples(const CampaignOptions& o, double period) {
  return std::max(1, static_cast<int>(std::lround(o.read_s / period)));
}

struct Plant {
  ModelPtr model;
  DataPtr data, scratch;  // scratch: mj_setConst's workspace while a run goes on
  std::unique_ptr<CraneModel> crane;
};

// Today's campaign: placed at rest at the pose, settled, read exactly.
void PlacedExact(Plant& p, const CampaignOptions& o, int i, const kinematics::CylinderPositions& pose,
                 controller::Measurement* rows) {
  mjModel* m = p.model.get();
  mjData* d = p.data.get();
  const CraneModel& crane = *p.crane;
  for (int k = 0; k < 2; ++k) {
    const double payload = k == 0 ? 0.0 : o.payload_kg;
    crane.SetPayload(m, d, payload);
    SolveStatic(m, d, crane, pose);
    HoldWithActuators(m, d, crane);
    const double t0 = d->time;
    while (d->time - t0 < o.settle_s - 1e-9) mj_step(m, d);
    mj_forward(m, d);
    const auto tip = crane.Tip(d);
    controller::Measurement r;
    r.point = i;
    r.payload_kg = payload;
    r.x_m = crane.Reading(m, d, 0).position;
    r.x_k = crane.Reading(m, d, 1).position;
    r.x_t = crane.Reading(m, d, 2).position;
    r.tip_x = tip.x;
    r.tip_z = tip.z;
    r.p_a_main = crane.Reading(m, d, 0).p_a;
    r.p_b_main = crane.Reading(m, d, 0).p_b;
    rows[k] = r;
  }
}

// Placed at rest as today, but read through the transducers and the tracker
// with their noise, averaged over the window (valves closed throughout).
void PlacedNoisy(Plant& p, const CampaignOptions& o, int i, int index, const kinematics::CylinderPositions& pose,
                 controller::Measurement* rows) {
  mjModel* m = p.model.get();
  mjData* d = p.data.get();
  const CraneModel& crane = *p.crane;
  constexpr double kPeriod = controller::kControlPeriod;  // as a logger would sample [s]
  scenario::SensorSpec sensors = o.sensors;
  sensors.seed = StreamSeed(o.seed, index, 0);
  VirtualTracker tracker(o.tracker, StreamSeed(o.seed, index, 1));
  for (int k = 0; k < 2; ++k) {
    const double payload = k == 0 ? 0.0 : o.payload_kg;
    mj_resetData(m, d);
    crane.SetPayload(m, d, payload);
    SolveStatic(m, d, crane, pose);
    HoldWithActuators(m, d, crane);
    d->time = 0.0;
    SimulatedCrane io(m, d, crane);
    io.SetSensors(sensors);
    sensors.seed = SplitMix64(sensors.seed);  // the loaded reading's own noise
    io.Configure(0.0);
    Mean mean;
    controller::CraneState s;
    const int n = Samples(o, kPeriod);
    for (int j = 0; j < n; ++j) {
      const double t = o.settle_s + (j + 1 - n) * kPeriod;  // the window ends at settle_s
      if (io.Read(std::max(t, 0.0), kPeriod, s) != controller::IoStatus::kOk) {
        throw std::runtime_error(fmt::format("campaign pose {} (Halton index {}): {}", i, index, io.fault()));
      }
      mean.Add(s, tracker.Measure(io.TrackerTip()));
    }
    rows[k] = mean.Row(i, payload);
  }
}

// The laboratory's way: driven by the position controller from the previous
// pose, held, read; the payload lifted, held, read.
void Driven(Plant& p, const CampaignOptions& o, int i, int index, const kinematics::CylinderPositions& pose,
            controller::Measurement* rows) {
  mjModel* m = p.model.get();
  mjData* d = p.data.get();
  const CraneModel& crane = *p.crane;
  const kinematics::CylinderPositions start = HaltonPose(o, index - 1);
  // A fresh state each pose (no solver warm start from the worker's last
  // pose): the rows do not depend on which worker ran them.
  mj_resetData(m, d);
  crane.SetPayload(m, d, 0.0);
  SolveStatic(m, d, crane, start);
  HoldWithActuators(m, d, crane);
  d->time = 0.0;

  controller::ControllerConfig config;  // the paper's path control, compensators off
  config.position_control = true;
  config.static_compensation = config.dynamic_compensation = false;
  controller::DeflectionController ctrl(config, nullptr);
  SimulatedCrane io(m, d, crane);
  scenario::SensorSpec sensors = o.sensors;
  sensors.seed = StreamSeed(o.seed, index, 0);
  io.SetSensors(sensors);
  VirtualTracker tracker(o.tracker, StreamSeed(o.seed, index, 1));
  const double ts = controller::kControlPeriod;

  // The schedule on the controller's 100 Hz grid [ticks].
  constexpr double kPathStart = 0.5;  // [s]
  const double path_s = std::max(scenario::PathDuration(start, pose), ts);
  auto ticks = [&](double s) { return std::lround(s / ts); };
  const int n = Samples(o, ts);
  // Hold drive_settle_s, then the n samples of the reading; the same after the lift.
  const long read0_end = ticks(kPathStart + path_s + o.drive_settle_s) + n;  // last sample of the unloaded reading
  const long ramp_from = read0_end + 1, ramp_to = ramp_from + ticks(o.load_ramp_s);
  const long read1_end = ramp_to + ticks(o.drive_settle_s) + n;
  Mean unloaded, loaded;
  controller::CraneState state;
  io.Configure(0.0);
  io.Activate(0.0);
  for (long k = 0; k <= read1_end; ++k) {
    const double t = k * ts;
    if (k >= ramp_from && k <= ramp_to) {
      // Minimum-jerk lift: the rope takes the payload's weight smoothly.
      const double u = ramp_to > ramp_from ? static_cast<double>(k - ramp_from) / (ramp_to - ramp_from) : 1.0;
      crane.SetPayload(m, p.scratch.get(), o.payload_kg * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u));
    }
    if (io.Read(t, ts, state) != controller::IoStatus::kOk) {
      throw std::runtime_error(fmt::format("campaign pose {} (Halton index {}): {}", i, index, io.fault()));
    }
    if (k == 0)
      ctrl.SetPath(controller::Trajectory(state.position, {pose.x_m, pose.x_k, pose.x_t}, kPathStart, path_s));
    const auto& out = ctrl.Step(state);
    if (io.Write(t, ts, out.command) != controller::IoStatus::kOk) {
      throw std::runtime_error(fmt::format("campaign pose {} (Halton index {}): {}", i, index, io.fault()));
    }
    if (k > read0_end - n && k <= read0_end) unloaded.Add(state, tracker.Measure(io.TrackerTip()));
    if (k > read1_end - n) loaded.Add(state, tracker.Measure(io.TrackerTip()));
  }
  rows[0] = unloaded.Row(i, 0.0);
  rows[1] = loaded.Row(i, o.payload_kg);
}

}  // namespace

double VirtualTracker::Sigma(const kinematics::TipPosition& tip) const {
  const double dx = tip.x - spec_.station[0], dy = spec_.station[1], dz = tip.z - spec_.station[2];
  return spec_.noise + spec_.noise_per_m * std::sqrt(dx * dx + dy * dy + dz * dz);
}

kinematics::TipPosition VirtualTracker::Measure(const kinematics::TipPosition& exact) {
  if (spec_.Ideal()) return exact;
  const double s = Sigma(exact);
  auto t = exact;
  t.x += s * normal_();
  t.z += s * normal_();
  return t;
}

CampaignOptions RealisticCampaign(CampaignOptions o, const scenario::SensorSpec& sensors) {
  o.drive = true;
  o.sensors = sensors;
  o.tracker = kLaserTrackerClass;
  o.read_s = 5.0;
  return o;
}

std::vector<kinematics::CylinderPositions> CampaignPoses(const CampaignOptions& o) {
  std::vector<kinematics::CylinderPositions> poses;
  for (int i = 0; i < o.points; ++i) poses.push_back(HaltonPose(o, o.first + i));
  return poses;
}

std::vector<controller::Measurement> RunCampaign(const std::string& model_path, const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress) {
  const auto model = LoadModel(model_path);
  return RunCampaign(model.get(), {}, o, progress);
}

std::vector<controller::Measurement> RunCampaign(const mjModel* base, const scenario::ModelOverrides& overrides,
                                                 const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress) {
  const auto poses = CampaignPoses(o);
  std::vector<controller::Measurement> rows(2 * poses.size());
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  const int n = static_cast<int>(poses.size());
  // One copy of the model (with the overrides), data and crane per thread, made on the thread's first pose.
  std::vector<Plant> plants(Workers(n, o.jobs));
  ParallelFor(n, o.jobs, [&](int i, int w) {
    Plant& p = plants[w];
    if (!p.model) {
      p.model.reset(mj_copyModel(nullptr, base));
      if (!p.model) throw std::runtime_error("campaign: cannot copy the model");
      p.crane = std::make_unique<CraneModel>(p.model.get());
      ApplyModelOverrides(p.model.get(), *p.crane, overrides);
      p.data = MakeData(p.model.get());
      p.scratch = MakeData(p.model.get());
    }
    if (o.drive) {
      Driven(p, o, i, o.first + i, poses[i], &rows[2 * i]);
    } else if (o.Realistic()) {
      PlacedNoisy(p, o, i, o.first + i, poses[i], &rows[2 * i]);
    } else {
      PlacedExact(p, o, i, poses[i], &rows[2 * i]);
    }
    const int finished = ++done;
    if (progress) {
      std::lock_guard<std::mutex> lock(progress_mutex);
      progress(finished, n);
    }
  });
  return rows;
}

}  // namespace crane::studies
