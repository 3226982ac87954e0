#include "controller/filter/frequency_identifier.h"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace crane::controller {

void FrequencyIdentifier::Reset() {
  ratio_ = 1.0;
  updates_ = 0;
  measured_ = 0.0;
  primed_ = false;
  x1_ = x2_ = y1_ = y2_ = 0.0;
  k_ = 0;
  side_ = 0;
  last_zero_ = peak_ = 0.0;
  crossings_ = 0;
  std::fill(std::begin(c_time_), std::end(c_time_), 0.0);
  std::fill(std::begin(c_peak_), std::end(c_peak_), 0.0);
}

double FrequencyIdentifier::Step(double x, double omega_prior) {
  const double t = static_cast<double>(k_++) * ts_;
  const double omega_c = ratio_ * omega_prior;  // exactly the prior until the first update
  if (!primed_) {
    // As if the input had always been x: a static load pressure is no step.
    primed_ = true;
    x1_ = x2_ = x;
    y1_ = y2_ = 0.0;
    return omega_c;
  }
  // Bandpass resonator H(s) = (w/Q) s / (s^2 + (w/Q) s + w^2), bilinear with
  // the centre prewarped: unit gain and zero phase at w, zero at DC.
  const double w0 = omega_c * ts_;
  const double alpha = std::sin(w0) / (2.0 * c_.quality);
  const double a0 = 1.0 + alpha;
  const double y = (alpha * (x - x2_) + 2.0 * std::cos(w0) * y1_ - (1.0 - alpha) * y2_) / a0;

  // The latest sign change of y, interpolated between the samples.
  if ((y1_ < 0.0) != (y < 0.0)) last_zero_ = t - ts_ + ts_ * y1_ / (y1_ - y);
  // Hysteresis: a crossing counts once y has swung past the other side's threshold.
  const double h = 0.5 * c_.min_amplitude_bar;
  const int side = y > h ? 1 : (y < -h ? -1 : side_);
  if (side != side_) {
    if (side_ != 0) Crossing(last_zero_, omega_prior);
    side_ = side;
    peak_ = 0.0;
  }
  peak_ = std::max(peak_, std::abs(y));

  x2_ = x1_;
  x1_ = x;
  y2_ = y1_;
  y1_ = y;
  return ratio_ * omega_prior;
}

void FrequencyIdentifier::Crossing(double t, double omega_prior) {
  for (int i = 3; i > 0; --i) {
    c_time_[i] = c_time_[i - 1];
    c_peak_[i] = c_peak_[i - 1];
  }
  c_time_[0] = t;
  c_peak_[0] = peak_;  // the half-cycle this crossing ends
  crossings_ = std::min(crossings_ + 1, 4);
  if (crossings_ < 4) return;

  // Two full periods, overlapping by a half-cycle, over three half-cycles.
  const double p0 = c_time_[0] - c_time_[2], p1 = c_time_[1] - c_time_[3];
  const double a = c_.min_amplitude_bar;
  if (c_peak_[0] < a || c_peak_[1] < a || c_peak_[2] < a) return;  // not excited: hold
  const double p_min = 2.0 * M_PI / (c_.max_ratio * omega_prior), p_max = 2.0 * M_PI / (c_.min_ratio * omega_prior);
  if (p0 < p_min || p0 > p_max || p1 < p_min || p1 > p_max) return;  // not this mode
  if (std::abs(p0 - p1) > c_.period_tolerance * p0) return;          // not one steady oscillation
  if (c_peak_[0] < std::exp(-2.0 * M_PI * c_.max_damping_ratio) * c_peak_[2]) return;  // the resonator's own ringing
  measured_ = 2.0 * M_PI / (0.5 * (p0 + p1));
  ratio_ = std::clamp(ratio_ + c_.gain * (measured_ / omega_prior - ratio_), c_.min_ratio, c_.max_ratio);
  ++updates_;
}

}  // namespace crane::controller
