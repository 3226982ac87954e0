// Eq. 54: the crane tip's first vertical eigenfrequency estimated from the
// telescope length, fitted to laboratory measurements for x_t in 2.9-4.6 m.
#pragma once

namespace crane::controller {

// x_t [m] -> omega [rad/s].
constexpr double EstimatedTipFrequency(double x_t) {
  return 0.11 * x_t * x_t - 1.716 * x_t + 11.63;
}

}  // namespace crane::controller
