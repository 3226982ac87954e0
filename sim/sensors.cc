#include "sim/sensors.h"

#include <cmath>

#include "core/random.h"

namespace crane::sim {
namespace {

double Quantize(double v, double step) { return step > 0.0 ? step * std::round(v / step) : v; }

}  // namespace

Sensors::Sensors(const scenario::SensorSpec& spec, double step)
    : spec_(spec),
      delay_steps_(static_cast<int>(std::lround(spec.delay / step))),
      ring_(static_cast<size_t>(delay_steps_) + 1),
      normal_(spec.seed) {}

void Sensors::Record(const controller::CraneState& exact) {
  ring_[static_cast<size_t>(recorded_ % static_cast<long>(ring_.size()))] = exact;
  ++recorded_;
}

void Sensors::Measure(controller::CraneState& out) {
  const double now = out.time;
  if (recorded_ > 0) {
    // Before `delay` has passed the crane was at rest where it started: the oldest reading.
    const long back = std::min<long>(delay_steps_, recorded_ - 1);
    out = ring_[static_cast<size_t>((recorded_ - 1 - back) % static_cast<long>(ring_.size()))];
  }
  out.time = now;
  for (int i = 0; i < 3; ++i) {
    out.position[i] = Quantize(out.position[i] + spec_.position_bias[i] + spec_.position_noise * normal_(),
                               spec_.position_resolution);
    out.p_a[i] =
        Quantize(out.p_a[i] + spec_.pressure_bias.a[i] + spec_.pressure_noise * normal_(), spec_.pressure_resolution);
    out.p_b[i] =
        Quantize(out.p_b[i] + spec_.pressure_bias.b[i] + spec_.pressure_noise * normal_(), spec_.pressure_resolution);
  }
}

}  // namespace crane::sim
