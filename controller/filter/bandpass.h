// Adaptive critically damped bandpass of eq. 55-62: a first-order highpass
// then a first-order lowpass at the same corner omega_f, gain 2, with omega_f
// updated every sample (eq. 58) so it follows the tip eigenfrequency.
#pragma once

#include "controller/io/control_period.h"

namespace crane::controller {

class AdaptiveBandpass {
 public:
  explicit AdaptiveBandpass(double sample_time = kControlPeriod) : ts_(sample_time) {}

  // One sample: input x, centre frequency omega_f [rad/s] for this sample.
  // The first sample after Reset only primes the state (output 0), so a
  // constant input (the static load pressure) never shows as a step.
  double Step(double x, double omega_f);
  void Reset() { primed_ = false; y_hp_ = y_lp_ = x_prev_ = 0.0; }
  double sample_time() const { return ts_; }

 private:
  double ts_;
  bool primed_ = false;
  double x_prev_ = 0.0, y_hp_ = 0.0, y_lp_ = 0.0;
};

}  // namespace crane::controller
