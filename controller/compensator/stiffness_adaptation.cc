#include "controller/compensator/stiffness_adaptation.h"

#include <algorithm>
#include <cmath>

namespace crane::controller {

namespace {

FrequencyIdentifierConfig HeldCentre() {
  FrequencyIdentifierConfig c;
  c.gain = 1e-9;  // the resonator stays at eq. 54: measured_ is each period's own
  return c;
}

}  // namespace

StiffnessAdaptation::StiffnessAdaptation(const StiffnessAdaptationConfig& c)
    : c_(c), identifier_(kControlPeriod, HeldCentre()) {}

void StiffnessAdaptation::Reset() {
  identifier_.Reset();
  seen_updates_ = periods_ = 0;
  sum_ratio_ = 0.0;
  mean_ratio_ = NAN;
  scale_ = 1.0;
  done_ = false;
}

void StiffnessAdaptation::Step(double t, double p_load_bar, double omega_eq54, double payload_kg,
                               double estimator_payload_kg) {
  if (!c_.enabled || done_) return;
  if (t < c_.window_s) {
    identifier_.Step(p_load_bar, omega_eq54);
    const int updates = identifier_.updates();
    if (updates > seen_updates_) {  // a period accepted this step
      const double ratio = identifier_.last_measured() / omega_eq54;
      if (updates > c_.skip_periods) {
        sum_ratio_ += ratio;
        ++periods_;
      }
    }
    seen_updates_ = updates;
    return;
  }
  done_ = true;
  if (periods_ < c_.min_periods) return;  // no ringing to time: the estimator as trained
  mean_ratio_ = sum_ratio_ / periods_;
  const double r = c_.reference_ratio / mean_ratio_;
  // The mode's mass at the tip with the payload now over at the calibration.
  const double mass =
      std::isfinite(payload_kg) && std::isfinite(estimator_payload_kg)
          ? (c_.structure_mass_kg + std::max(payload_kg, 0.0)) / (c_.structure_mass_kg + estimator_payload_kg)
          : 1.0;
  const double dynamic = r * r / mass;  // C_d / C_d0: omega^2 m_eff = 1 / C_d
  scale_ = std::clamp((dynamic - (1.0 - c_.static_share)) / c_.static_share, c_.min_scale, c_.max_scale);
}

}  // namespace crane::controller
