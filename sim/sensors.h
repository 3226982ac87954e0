// The crane's transducers on the plant side: what the simulated crane (and
// through it the virtual ECU) reports instead of the exact state. Per
// channel a bias, Gaussian noise and quantization, and one transport delay
// for all (scenario key `sensors`, scenario::SensorSpec; docs/model.md,
// "Sensors", for the datasheet figures of the shipped realistic values).
// Storage is allocated once here; Record and Measure do not allocate.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "controller/io/crane_io.h"
#include "core/random.h"
#include "scenario/run_spec.h"

namespace crane::sim {

class Sensors {
 public:
  // `step` is the physics time step [s]: the delay is a whole number of them.
  Sensors(const scenario::SensorSpec& spec, double step);

  // The exact readings after one physics step (and once at the start).
  void Record(const controller::CraneState& exact);
  // What the transducers give now: the reading `delay` ago, biased, noisy,
  // quantized. The time stamp is the present one.
  void Measure(controller::CraneState& out);

  bool ideal() const { return spec_.Ideal(); }
  int delay_steps() const { return delay_steps_; }

 private:
  scenario::SensorSpec spec_;
  int delay_steps_;
  std::vector<controller::CraneState> ring_;  // the last delay_steps_ + 1 readings
  long recorded_ = 0;
  NormalStream normal_;  // standard normal, the same sequence on every platform
};

}  // namespace crane::sim
