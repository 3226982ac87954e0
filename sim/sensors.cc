#include "sim/sensors.h"

#include <cmath>
#include <numbers>

namespace crane::sim {
namespace {

// SplitMix64: a 64-bit generator whose output is fixed by its definition
// (unlike std::normal_distribution's, which differs between libraries).
std::uint64_t Next(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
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
  const double u1 = (static_cast<double>(Next(rng_) >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(Next(rng_) >> 11) * 0x1.0p-53;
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
