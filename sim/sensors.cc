#include "sim/sensors.h"

#include <cmath>
#include <numbers>

#include "core/random.h"

namespace crane::sim {
namespace {

// The SplitMix64 stream (core/random.h): the word at s, then s advanced.
std::uint64_t Next(std::uint64_t& s) {
  const std::uint64_t w = SplitMix64(s);
  s += kSplitMixIncrement;
  return w;
}

double Quantize(double v, double step) { return step > 0.0 ? step * std::round(v / step) : v; }

}  // namespace

Sensors::Sensors(const scenario::SensorSpec& spec, double step)
    : spec_(spec),
      delay_steps_(static_cast<int>(std::lround(spec.delay / step))),
      ring_(static_cast<size_t>(delay_steps_) + 1),
      rng_(spec.seed) {}

void Sensors::Record(const controller::CraneState& exact) {
  ring_[static_cast<size_t>(recorded_ % static_cast<long>(ring_.size()))] = exact;
  ++recorded_;
}

double Sensors::Normal() {
  // Box-Muller on 53-bit uniforms in (0, 1].
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = Unit53(Next(rng_)) + 0x1.0p-53;  // (0, 1]: the log stays finite
  const double u2 = Unit53(Next(rng_));
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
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
    out.position[i] = Quantize(out.position[i] + spec_.position_bias[i] + spec_.position_noise * Normal(),
                               spec_.position_resolution);
    out.p_a[i] = Quantize(out.p_a[i] + spec_.pressure_bias + spec_.pressure_noise * Normal(), spec_.pressure_resolution);
    out.p_b[i] = Quantize(out.p_b[i] + spec_.pressure_bias + spec_.pressure_noise * Normal(), spec_.pressure_resolution);
  }
}

}  // namespace crane::sim
