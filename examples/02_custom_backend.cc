// Example 2: a crane interface of your own. The controller sees a crane only
// through controller::CraneInterface (read sensors, write valves, time
// passed in, a status result, a lifecycle); here it drives an idealized
// crane whose cylinders move at the valve command times their full speed.
// No MuJoCo: this is the shape of a backend for another simulator or a
// real crane's bus.
#include <cmath>
#include <cstdio>

#include "controller/deflection_controller.h"
#include "controller/io/crane_io.h"

namespace {

class IdealCrane : public crane::controller::CraneInterface {
 public:
  explicit IdealCrane(crane::controller::Vec3 start) : x_(start) {}

 protected:
  // Connecting to a real crane would go here; a fault would call Fail(why, time).
  crane::controller::IoStatus OnConfigure(double) override { return crane::controller::IoStatus::kOk; }
  crane::controller::IoStatus DoRead(double time, double period, crane::controller::CraneState& s) override {
    for (int i = 0; i < 3; ++i) x_[i] += u_[i] * kSpeed[i] * period;  // the last command, held for a period
    s.time = time;
    s.position = x_;
    s.p_a = {130e5, 110e5, 20e5};  // [Pa]: a crane at rest under its load, roughly
    s.p_b = {10e5, 10e5, 20e5};
    return crane::controller::IoStatus::kOk;
  }
  // Neutral unless active: the base class enforces it.
  crane::controller::IoStatus DoWrite(double, double, const crane::controller::ValveCommand& c) override {
    u_ = c.u;
    return crane::controller::IoStatus::kOk;
  }

 private:
  static constexpr double kSpeed[3] = {1 / 30.16, 1 / 26.51, 1 / 3.33};  // [m/s] at full command (Table 7)
  crane::controller::Vec3 x_, u_{};
};

}  // namespace

int main() {
  using namespace crane::controller;
  const Vec3 from{0.395, 0.6151, 4.168}, to{0.4869, 0.6161, 2.015};  // section 7's path [m]
  ControllerConfig config;
  config.deadband_compensation = false;  // the ideal crane's valves have no deadband
  DeflectionController ctrl(config, nullptr);
  ctrl.SetPath(Trajectory(from, to, 0.5, 25.0));
  IdealCrane crane(from);
  crane.Configure(0.0);
  crane.Activate(0.0);
  CraneState s;
  for (long k = 0; k <= 3000; ++k) {
    const double t = k * kControlPeriod;  // 10 ms (controller/io/control_period.h)
    crane.Read(t, kControlPeriod, s);
    crane.Write(t, kControlPeriod, ctrl.Step(s).command);
  }
  crane.Deactivate(30.0);
  double worst = 0;
  for (int i = 0; i < 3; ++i) worst = std::fmax(worst, std::abs(s.position[i] - to[i]));
  std::printf("02_custom_backend: at t = 30 s the cylinders are within %.3f mm of the path's end\n", 1e3 * worst);
  return worst < 1e-3 ? 0 : 1;
}
