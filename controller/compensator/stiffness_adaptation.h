// Not in the paper: the static compensation scaled by the crane's compliance as it is in service,
// from the first mode's frequency identified online (issue 23 part 4, docs/controller.md,
// "Drift after calibration").
//
// Why the frequency tells the deflection: the payload's static deflection is its weight times the
// tip's static compliance C_s (the joint and the structure: the position loops take the oil
// columns' compression out at rest), and the first vertical mode is omega^2 = 1 / (C_d m_eff) with
// the dynamic compliance C_d = C_s + C_o (at 7 rad/s the oil columns are springs in series) and
// the mode's effective mass m_eff = m_s + m_p at the tip (the structure's share m_s and the
// payload). With sigma = C_s0 / C_d0, the static share of the calibrated crane's dynamic
// compliance, a crane whose joint has drifted since its calibration needs the estimate scaled by
//   C_s / C_s0 = (C_d / C_d0 - (1 - sigma)) / sigma,  C_d / C_d0 = (omega0 / omega)^2 (m_s + m_p0) / (m_s + m_p),
// omega0 the frequency identified on the calibrated crane with the estimator's payload m_p0 and
// m_p the payload estimated now (the payload adaptation's). Both frequencies are ratios to eq. 54
// at the pose where they are identified, so the reference is one number. The frequency cannot tell
// a softer joint from softer oil (C_o: hot oil, air): a bulk modulus drift reads as a joint drift
// (docs/controller.md, "Drift after calibration", for what that costs).
// The excitation: the dynamic compensator damps the mode (zeta 0.5), so nothing rings while it
// works. At the controller's start, for `window` seconds, the dynamic compensator is held off and
// the static compensation is not yet faded in; the main valve gets one short pulse, and the crane
// rings at its own mode (zeta 0.02-0.05). The mean of the periods the identifier accepts in the
// window gives omega; the scale is fixed at the window's end and held for the run. Too few
// periods accepted (no excitation, a crane that does not ring): the scale stays 1, the estimator
// as trained.
// Fixed-size state: Step allocates nothing.
#pragma once

#include <cmath>

#include "controller/filter/frequency_identifier.h"

namespace crane::controller {

struct StiffnessAdaptationConfig {
  bool enabled = false;
  double window_s = 6.0;          // from the controller's first step [s]
  double pulse_start_s = 0.5;     // pulse on the main valve, from the first step [s]
  double pulse_s = 0.1;           // its length [s]
  double pulse = 0.5;             // its command, added before eq. 66 [-]
  // omega0 over eq. 54 on the calibrated crane at the identification's pose (the lab path's start)
  // with the estimator's payload, by this procedure: crane batch sweeps/drift-reference.yaml,
  // case-0000 (docs/controller.md, "Drift after calibration"). The shipped estimator's crane's.
  double reference_ratio = 0.9619;
  // m_s, the structure's share of the mode's effective mass at the tip [kg]; from the calibrated
  // crane's frequencies at two payloads (same section).
  double structure_mass_kg = 265.0;
  // sigma, the static compliance's share of the mode's (the rest is the oil columns'), from the
  // mode's sensitivity to the joint's stiffness (same section) [-].
  double static_share = 0.542;
  int skip_periods = 1;           // the first accepted periods, still in the resonator's onset (+0.3%)
  int min_periods = 3;            // accepted periods after those, needed to trust the window's mean
  double min_scale = 0.7, max_scale = 1.4;  // a plausible drift of the compliance [-]
};

class StiffnessAdaptation {
 public:
  explicit StiffnessAdaptation(const StiffnessAdaptationConfig& c = {});
  void Reset();

  // Seconds since the controller's first step: within the window, nothing else acts on the crane.
  bool InWindow(double t) const { return c_.enabled && t < c_.window_s; }
  // The main valve's excitation at t [-].
  double Pulse(double t) const {
    return c_.enabled && t >= c_.pulse_start_s && t < c_.pulse_start_s + c_.pulse_s ? c_.pulse : 0.0;
  }
  // One step at t: the load pressure of eq. 52 [bar], eq. 54 here [rad/s], the payload estimated
  // now [kg] and the estimator's, m_p0 [kg].
  void Step(double t, double p_load_bar, double omega_eq54, double payload_kg, double estimator_payload_kg);

  double scale() const { return scale_; }           // C / C0, 1 until the window has ended [-]
  double ratio() const { return mean_ratio_; }      // omega over eq. 54 in the window; NaN if none
  int periods() const { return periods_; }          // accepted in the window
  bool done() const { return done_; }

 private:
  StiffnessAdaptationConfig c_;
  FrequencyIdentifier identifier_;
  int seen_updates_ = 0;
  int periods_ = 0;
  double sum_ratio_ = 0.0;
  double mean_ratio_ = NAN;
  double scale_ = 1.0;
  bool done_ = false;
};

}  // namespace crane::controller
