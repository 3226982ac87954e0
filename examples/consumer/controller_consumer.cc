// The deflection controller from an installed crane package: the nominal
// crane, the installed estimator weights, one made-up sensor reading, and the
// valve command it gives. No MuJoCo.
#include <cstdio>

#include <crane/controller/deflection_controller.h>

int main() {
  using namespace crane::controller;
  const DeflectionEstimator estimator = DeflectionEstimator::Load(CRANE_WEIGHTS);
  ControllerConfig config;
  config.static_compensation = true;
  config.dynamic_compensation = true;
  DeflectionController ctrl(config, &estimator);  // on its nominal crane (controller/kinematics/nominal.h)
  const Vec3 from{0.395, 0.6151, 4.168}, to{0.4869, 0.6161, 2.015};  // section 7's path [m]
  ctrl.SetPath(Trajectory(from, to, 0.5, 25.0));
  CraneState s;
  s.position = {0.396, 0.614, 4.168};  // [m], a little off the path's start
  s.p_a = {130e5, 110e5, 20e5};        // [Pa]: loaded, roughly
  s.p_b = {10e5, 10e5, 20e5};
  const ControllerOutput* out = nullptr;
  for (int k = 0; k <= 300; ++k) {  // 3 s at 100 Hz, the crane held where it is
    s.time = 0.01 * k;
    out = &ctrl.Step(s);
  }
  std::printf("controller_consumer: t = %.2f s, u = [%.4f, %.4f, %.4f], estimated deflection [%.2f, %.2f] mm\n",
              out->time, out->command.u[0], out->command.u[1], out->command.u[2], 1e3 * out->delta.x(),
              1e3 * out->delta.y());
  for (double u : out->command.u) {
    if (!(u >= -1 && u <= 1)) return 1;
  }
  return 0;
}
