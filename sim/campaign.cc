#include "sim/campaign.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "sim/analysis.h"
#include "sim/model.h"

namespace crane::sim {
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
  std::atomic<int> next{0}, done{0};
  std::mutex progress_mutex;
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    try {
      auto model = LoadModel(model_path);
      auto data = MakeData(model.get());
      mjModel* m = model.get();
      mjData* d = data.get();
      const Crane crane(m);
      for (int i = next++; i < static_cast<int>(poses.size()); i = next++) {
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
        const int n = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          progress(n, static_cast<int>(poses.size()));
        }
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
      next = static_cast<int>(poses.size());
    }
  };
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return rows;
}

}  // namespace crane::sim
