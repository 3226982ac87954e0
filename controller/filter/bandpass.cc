#include "controller/filter/bandpass.h"

namespace crane::controller {

double AdaptiveBandpass::Step(double x, double omega_f) {
  if (!primed_) {
    primed_ = true;
    x_prev_ = x;
    return 0.0;
  }
  const double a = 1.0 / (1.0 + omega_f * ts_);  // eq. 59
  y_hp_ = a * y_hp_ + a * (x - x_prev_);          // eq. 60
  y_lp_ = a * y_lp_ + (1.0 - a) * y_hp_;          // eq. 61
  x_prev_ = x;
  return 2.0 * y_lp_;                             // eq. 62
}

}  // namespace crane::controller
