#include "scenario/run_spec.h"

#include <algorithm>
#include <fmt/format.h>

#include "core/errors.h"
#include "core/install_paths.h"

#include "controller/path/trajectory.h"

namespace crane::scenario {

double PathDuration(const kinematics::CylinderPositions& from, const kinematics::CylinderPositions& to,
                    double fraction) {
  const controller::ControllerConfig c;
  controller::Vec3 v_max{};
  const controller::Vec3 a{from.x_m, from.x_k, from.x_t}, b{to.x_m, to.x_k, to.x_t};
  for (int i = 0; i < 3; ++i) v_max[i] = 1.0 / (b[i] >= a[i] ? c.kff_out[i] : c.kff_in[i]);
  return controller::Trajectory::Duration(a, b, v_max, fraction);
}

controller::Trajectory PathFromMeasured(const RunSpec& run, const controller::Vec3& measured) {
  const double planned = run.path_duration > 0 ? run.path_duration : PathDuration(run.from, run.to, run.speed_fraction);
  const double own = PathDuration({measured[0], measured[1], measured[2]}, run.to, run.speed_fraction);
  if (!(own <= 36000.0)) {  // scenario.h's kMaxDuration; a derived value, checked where it is computed
    throw InputError(
        fmt::format("path.speed_fraction: {} gives the path from the measured pose [{:.4f}, {:.4f}, {:.4f}] m "
                    "a duration of {:g} s, more than 36000 s",
                    run.speed_fraction, measured[0], measured[1], measured[2], own));
  }
  return controller::Trajectory(measured, {run.to.x_m, run.to.x_k, run.to.x_t}, run.path_start, std::max(planned, own));
}

std::string DefaultWeightsPath() { return core::SharePath("data/estimator_581kg.json"); }
std::string ScenarioDir() { return core::SharePath("scenarios"); }

double PathEnd(const RunSpec& run) {
  return run.path_start +
         (run.path_duration > 0 ? run.path_duration : PathDuration(run.from, run.to, run.speed_fraction));
}

double QuietFrom(const RunSpec& run) {
  double t = PathEnd(run);
  for (const auto& i : run.impulses) t = std::max(t, i.time + i.duration);
  return t;
}

}  // namespace crane::scenario
