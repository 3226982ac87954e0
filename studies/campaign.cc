#include "studies/campaign.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "core/parallel.h"
#include "sim/analysis.h"
#include "sim/model.h"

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

}  // namespace

std::vector<kinematics::CylinderPositions> CampaignPoses(const CampaignOptions& o) {
  std::vector<kinematics::CylinderPositions> poses;
  for (int i = 1; i <= o.points; ++i) {
    poses.push_back({o.lo.x_m + (o.hi.x_m - o.lo.x_m) * Halton(i, 2), o.lo.x_k + (o.hi.x_k - o.lo.x_k) * Halton(i, 3),
                     o.lo.x_t + (o.hi.x_t - o.lo.x_t) * Halton(i, 5)});
  }
  return poses;
}

std::vector<controller::Measurement> RunCampaign(const std::string& model_path, const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress) {
  const auto poses = CampaignPoses(o);
  std::vector<controller::Measurement> rows(2 * poses.size());
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  // One model, data and crane per thread, made on the thread's first pose.
  struct Plant {
    ModelPtr model;
    DataPtr data;
    std::unique_ptr<Crane> crane;
  };
  const int n = static_cast<int>(poses.size());
  std::vector<Plant> plants(Workers(n, o.jobs));
  ParallelFor(n, o.jobs, [&](int i, int w) {
    Plant& p = plants[w];
    if (!p.model) {
      p.model = LoadModel(model_path);
      p.data = MakeData(p.model.get());
      p.crane = std::make_unique<Crane>(p.model.get());
    }
    mjModel* m = p.model.get();
    mjData* d = p.data.get();
    const Crane& crane = *p.crane;
    for (int k = 0; k < 2; ++k) {
      const double payload = k == 0 ? 0.0 : o.payload_kg;
      crane.SetPayload(m, d, payload);
      SolveStatic(m, d, crane, poses[i]);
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
      rows[2 * i + k] = r;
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
