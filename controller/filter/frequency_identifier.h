// Not in the paper (its future work): online identification of the tip's
// first vertical eigenfrequency from the main cylinder's load pressure, for
// the adaptive bandpass to use instead of eq. 54 alone.
//
// Method: the load pressure through a second-order resonator (a bandpass of
// quality Q, bilinear with prewarping) centred at the present estimate; the
// times of its zero crossings (linearly interpolated between samples, taken
// through a hysteresis of half the excitation threshold so that noise makes
// none); every crossing gives the full period since the crossing before the
// previous one. A period is accepted only when the three half-cycles it and
// the one before span each peaked above the excitation threshold, both
// periods lie within the plausible range and agree with each other, and the
// peaks one period apart decay no faster than a mode of damping ratio
// max_damping_ratio would (a pulse rings the resonator at its own frequency
// and its own, faster, decay). The
// estimate is a ratio to eq. 54 (so that it follows the telescope as eq. 54
// does), starts at exactly 1, moves by `gain` of the way to each accepted
// measurement, is clamped to [min_ratio, max_ratio], and is held while
// nothing is accepted. docs/controller.md, "Frequency identification".
// Fixed-size state: Step allocates nothing.
#pragma once

#include "controller/io/control_period.h"

namespace crane::controller {

struct FrequencyIdentifierConfig {
  double min_ratio = 0.7;            // plausible range of the frequency over eq. 54's [-]
  double max_ratio = 1.4;
  double min_amplitude_bar = 1.0;    // excitation: each half-cycle's peak in the band [bar]
  double quality = 1.5;              // Q of the identification resonator [-]
  double period_tolerance = 0.1;     // two successive periods agree within this fraction
  // A mode decays more slowly than the resonator's own ringing (damping ratio
  // 1 / 2Q): peaks one period apart falling faster than this damping ratio
  // gives are a pulse ringing the resonator, not the crane [-].
  double max_damping_ratio = 0.2;
  double gain = 0.3;                 // fraction of the way to each accepted measurement
};

class FrequencyIdentifier {
 public:
  explicit FrequencyIdentifier(double sample_time = kControlPeriod, const FrequencyIdentifierConfig& config = {})
      : ts_(sample_time), c_(config) {}

  // One sample: load pressure [bar] and eq. 54's frequency for this sample
  // (the prior) [rad/s]. Returns the frequency to use [rad/s]: ratio() x prior.
  double Step(double p_load_bar, double omega_prior);
  void Reset();

  double ratio() const { return ratio_; }            // identified / eq. 54 [-]
  int updates() const { return updates_; }            // accepted periods since Reset
  double band() const { return y1_; }                 // the resonator's output [bar]
  double last_measured() const { return measured_; }  // omega of the last accepted period [rad/s]; 0 if none
  const FrequencyIdentifierConfig& config() const { return c_; }

 private:
  void Crossing(double t, double omega_prior);

  double ts_;
  FrequencyIdentifierConfig c_;
  double ratio_ = 1.0;
  int updates_ = 0;
  double measured_ = 0.0;
  // Resonator, direct form I.
  bool primed_ = false;
  double x1_ = 0.0, x2_ = 0.0, y1_ = 0.0, y2_ = 0.0;
  // Crossings.
  long k_ = 0;               // samples since Reset
  int side_ = 0;             // hysteresis comparator: +1 / -1, 0 before the first swing
  double last_zero_ = 0.0;   // time of the latest sign change of the band signal [s]
  double peak_ = 0.0;        // largest |band| since the last registered crossing [bar]
  int crossings_ = 0;        // registered since Reset (saturating)
  double c_time_[4] = {};    // the last four crossings' times, newest first [s]
  double c_peak_[4] = {};    // the peak of the half-cycle each ended [bar]
};

}  // namespace crane::controller
