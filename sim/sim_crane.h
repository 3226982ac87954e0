// The MuJoCo crane behind the controller's interface (controller/io): Read
// steps the physics in lockstep up to the requested time and returns what the
// crane's transducers give; Write sets the valve commands held until the next
// write. The virtual laser tracker and the load impulse are for evaluation
// and never reach the controller.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "controller/io/crane_io.h"
#include "sim/model.h"
#include "sim/sensors.h"
#include "scenario/run_spec.h"

namespace crane::sim {

using scenario::Impulse;

class SimulatedCrane : public controller::CraneInterface {
 public:
  // Drives m and d (not owned) from their present state; the crane must be
  // the hydraulic one.
  SimulatedCrane(const mjModel* m, mjData* d, const CraneModel& crane);
  // The same with what a run's spec asks of the simulated crane: every load
  // impulse and the sensor model (how lockstep and the virtual ECU build it).
  SimulatedCrane(const mjModel* m, mjData* d, const CraneModel& crane, const scenario::RunSpec& spec);

  // The transducers between the plant and the controller (sim/sensors.h);
  // ideal ones (the default) report the exact state.
  void SetSensors(const scenario::SensorSpec& spec);

  // A vertical force [N] on the payload during [from, to) [s]: the
  // laboratory's "load rapidly lifted", an impulse of force * (to - from).
  void SetLoadImpulse(double from, double to, double force);
  // Every impulse of a scenario, in time order; each takes over once the
  // previous one has ended (checked at every Read).
  void SetLoadImpulses(std::vector<Impulse> impulses);

  // Called after every physics step (and once at the start) with the state;
  // for recording, it must not change d.
  using Observer = std::function<void(const mjModel*, const mjData*)>;
  void SetObserver(Observer observer) {
    observer_ = std::move(observer);
    if (observer_) observer_(m_, d_);
  }

  // Evaluation only: the laser tracker's tip [m] at the last read.
  kinematics::TipPosition TrackerTip() const { return crane_.Tip(d_); }
  double time() const { return d_->time; }

 protected:
  controller::IoStatus DoRead(double time, double period, controller::CraneState& state) override;
  controller::IoStatus DoWrite(double time, double period, const controller::ValveCommand& command) override;

 private:
  const mjModel* m_;
  mjData* d_;
  const CraneModel& crane_;
  double impulse_from_ = 0.0, impulse_to_ = 0.0, impulse_force_ = 0.0;
  std::vector<Impulse> impulses_;
  size_t next_impulse_ = 0;
  std::optional<Sensors> sensors_;
  // The transducers' exact values, every circuit.
  void Readings(controller::CraneState& state) const;
  // The same, checked: false (and a fault) if not finite or past a stop.
  bool Exact(double time, controller::CraneState& state);
  Observer observer_;
};

}  // namespace crane::sim
