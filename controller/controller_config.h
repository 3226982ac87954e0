// The controller's configuration (Figure 3's blocks, Table 7's gains, the
// project's additions) and its validation, beside it so that every reader of
// the struct has its ranges.
#pragma once

#include <array>

#include "controller/compensator/static_compensator.h"
#include "controller/compensator/stiffness_adaptation.h"
#include "controller/path/oil_compression.h"
#include "controller/filter/frequency_identifier.h"
#include "controller/io/control_period.h"
#include "controller/paper_parameters.h"
#include "controller/path/deadband.h"

namespace crane::controller {

// The defaults below are the configuration the project recommends for a real
// crane (docs/controller.md, "Recommended configuration"): the paper's gains,
// eq. 66 with the paper's transition 0.01, plus integral action on the
// cylinder loops and payload adaptation, which the robustness studies and
// sweeps/configurations.yaml measure. Paper() is the paper's own.
struct ControllerConfig {
  // The paper's configuration: proportional loops (no integral action), eq. 66
  // with u~ = 0.01, no payload adaptation; the same blocks as this one.
  static ControllerConfig Paper() {
    ControllerConfig c;
    c.ki = {0.0, 0.0, 0.0};
    c.SetTransition(0.01);
    c.payload_adaptation = false;
    c.dynamic_pressure_model = false;
    c.dynamic_acceleration_model = false;
    c.integral_in_slow_motion = false;
    c.compression.enabled = false;
    c.deadband_adaptation_rate = {0.0, 0.0, 0.0};
    c.deadband_fade_in_rate = {0.0, 0.0, 0.0};
    return c;
  }
  // No period of its own: every block steps at kControlPeriod (controller/io/control_period.h).
  // Table 7.
  std::array<double, 3> kp = kPositionGain;       // position feedback [1/m]
  std::array<double, 3> kff_out = kFeedforwardOut;  // velocity feedforward, extending [s/m]
  std::array<double, 3> kff_in = kFeedforwardIn;    // retracting [s/m]
  // Not in the paper: integral action on each cylinder loop [1/(m s)], 0 =
  // the paper's proportional loops. It integrates only while the reference
  // rests (its velocity below 1 mm/s) and the error is within
  // integral_band, and its share of the command is bounded by
  // integral_limit: what it is for is the last millimetre a valve whose
  // deadband is wider than Table 6's leaves (docs/controller.md). It is
  // reset when the cylinder crosses its reference, and holds within
  // integral_deadzone of it (a few sensor noise levels), so that it does not
  // hunt.
  // The telescope's 0.5 (not 2): with 2 its stages, held by Coulomb friction,
  // stick while the integral winds and then jump 2-3 mm past the reference,
  // again and again (tip x hunting by 2 mm; sweeps/configurations.yaml).
  std::array<double, 3> ki{15.0, 20.0, 0.5};
  // Not in the paper either (off in its preset): while the path moves, the integral also runs where
  // a cylinder's reference moves slower than 1 mm/s (the static compensation's change of the
  // knuckle's reference through a motion, 0.05-0.3 mm/s, is slower than any valve beyond eq. 66's
  // transition moves its cylinder: 0.01 / k_ff, 0.7 mm/s), and there a crossing does not reset it;
  // it is reset when it pushes against the reference's direction. Off, the integral is reset at
  // every crossing and such a reference is followed by stick and slip (0.25 mm of knuckle, 5-7 mm
  // of tip). Before and after the path the rule at rest holds (the modified reference still steps
  // there with the payload scale), and integral_preload starts it at the path's end:
  // docs/controller.md, "During the motion".
  bool integral_in_slow_motion = true;
  double integral_rest_velocity = 1e-5;  // [m/s]
  // Not in the paper: at the path's end, and at the end of the static compensation's fade-in, a
  // cylinder off its reference (by more than the deadzone) has its integral set once to this share
  // of the valve's opening edge (eq. 66's u~, or the deadband itself without eq. 66) less its
  // proportional part, in the error's direction: from zero it would take u~ / (k_i e) to get there,
  // 14 s at 50 um of main cylinder. 0.9: the narrowest valve the imperfection set has (Table 6 x
  // 0.9) does not open on it. 0: off.
  double integral_preload = 0.9;    // [-]
  // Not in the paper: for integral_settle_window after the path's end, at rest and beyond the
  // deadzone, the integral grows at least at the valve's opening edge (as integral_preload) per this
  // time, whatever k_i e is. A crossing at the path's end (the cylinders are still settling) resets
  // the integral, and from zero k_i e needs 27 s at 25 um: the cylinders of the realistic sim path
  // sat 25 um off for the last 20 s. 3 s: with 1 the loaded crane's loops hunt without the dynamic
  // compensator (+-1.6 mm of tip at 0.94 s); the window: without it the loops of the robustness
  // study's cranes keep moving at rest (one stops settling). The telescope's 0, as its k_i: its
  // stages stick on Coulomb friction and jump. 0: off (docs/controller.md, "After the path").
  std::array<double, 3> integral_settle_time{3.0, 3.0, 0.0};  // [s]
  double integral_settle_window = 10.0;                        // [s]
  double integral_band = 0.02;      // [m]
  double integral_limit = 0.3;      // [-], of the valve command
  double integral_deadzone = 1e-5;  // [m]
  double k_pl = kPressureGain;                    // pressure feedback gain [1/bar]; u_comp = -k_pl p_L G_BP
  // Table 6 and eq. 66's transition region u~, the paper's 0.01. It leaves the
  // proportional loops a deadzone of u~ / k_p (0.67 mm main, 0.5 mm knuckle,
  // 5 mm telescope), which the integral action closes; a sharper transition
  // (0.001) makes eq. 66 a relay that hunts on a valve narrower than Table 6
  // (docs/controller.md, "Robustness").
  std::array<Deadband, 3> deadband{kMainDeadband, kKnuckleDeadband, kTelescopeDeadband};
  void SetTransition(double u) {
    for (auto& d : deadband) d.transition = u;
  }
  // Not in the paper: the deadbands eq. 66 inverts, as a fraction of the
  // above (Table 6). Below 1 the inverse under-opens a valve whose deadband is
  // Table 6's, which the integral action (ki) then closes; above the plant's
  // it over-opens, and the loop hunts (docs/controller.md). 1 = the paper's.
  double deadband_scale = 1.0;  // [-]
  // Not in the paper: the deadbands eq. 66 inverts, learned on the path. While the path moves
  // (after the static compensation's fade-in), a cylinder whose valve is commanded open in its
  // moving reference's direction widens them where it lags and narrows them where it leads, at this
  // rate per metre of error beyond the deadzone, as a share of that valve's deadband that way, by at
  // most the limit. One widening for the three valves and both directions (as deadband_scale): the
  // main valve's out-stroke teaches the knuckle's in-edge before the knuckle needs it. A valve
  // wider than believed otherwise leaves a moving cylinder a lag of (its extra deadband) /
  // ((1 - u+) k_p), 1.3 mm of main cylinder at 8%, which the integral, reset while the reference
  // moves, does not close; a narrower one hunts. Only with eq. 66; 0: that valve teaches nothing
  // (the telescope's: its stages' friction, not its valve, sets its lag). docs/controller.md,
  // "The valves' edges".
  std::array<double, 3> deadband_adaptation_rate{5.0, 5.0, 0.0};  // [1/(m s)]
  double deadband_adaptation_limit = 0.2;                          // [-]
  double deadband_adaptation_deadzone = 2e-4;                      // [m]
  // Not in the paper: in the static compensation's fade-in (the loaded crane's alone: 3.7 mm of
  // knuckle in 2 s on the lab path), from deadband_fade_in_from of it on, a cylinder lagging beyond
  // the deadzone widens them at deadband_fade_in_rate, as above; it never narrows them there. A
  // wider knuckle valve lags 0.5-0.6 mm through the fade-in and after it, which learning from the
  // fade-in's end closes only by 5-9 s (k_p / rate, 4 s); 20 = the knuckle's k_p: a time constant
  // of 1 s. A lead there is no narrower valve's sign: Table 6's knuckle leads by 0.17 mm as the
  // minimum-jerk fade-in stops. Its second half only, as its reference slows: in the first the
  // loaded loops lag it by their dynamics, up to 0.2 mm behind Table 6's valves at 581 kg and 0.29
  // mm at 700 kg (0.0021 learned from that put a crane without the dynamic compensator and with
  // eq. 66's sharp transition, 0.001, into a limit cycle); in the second an exact valve's cylinder
  // catches up.
  std::array<double, 3> deadband_fade_in_rate{0.0, 20.0, 0.0};  // [1/(m s)]
  double deadband_fade_in_from = 0.5;                            // [-]
  // Main cylinder's area ratio A_b / A_a for eq. 52.
  double main_area_ratio = kMainAreaRatio;
  // Blocks.
  bool position_control = true;       // trajectory, feedback, feedforward
  bool static_compensation = false;   // Figure 14 (needs an estimator)
  bool dynamic_compensation = false;  // section 4
  bool deadband_compensation = true;  // eq. 66 on every valve command
  // Not in the paper (its future work): the bandpass centre identified online
  // from the load pressure (controller/filter/frequency_identifier.h), as a
  // ratio to eq. 54 that starts at 1 and holds without excitation. Off: eq. 54.
  bool frequency_identification = false;
  FrequencyIdentifierConfig identification;
  // Not in the paper: scale the static compensator's estimate by the payload
  // estimated from the main cylinder's static load pressure (the estimator's
  // payload model), so that one estimator serves other payloads. The load
  // pressure is static only while the crane is quiet: the scale follows the
  // estimate only while the reference rests and the bandpassed load pressure
  // (the first mode's ringing) is within payload_quiet_band, and then at most
  // payload_rate per second. Without that gate the estimate closed a loop
  // load pressure -> scale -> references -> boom -> load pressure at the first
  // mode's frequency, which went unstable whenever the dynamic compensator
  // did not damp the mode (a +-0.37 m limit cycle; docs/controller.md).
  bool payload_adaptation = true;     // effective only with static_compensation
  double payload_filter_s = 1.0;      // low-pass time constant of the load pressure [s]
  double payload_quiet_band = 2.0;    // |G_BP p_L| below which the crane counts as quiet [bar]
  double payload_rate = 0.1;          // largest change of the scale per second [1/s]
  // The first mode taken out of the estimate's input (p_L - G_BP p_L). Off only to study the
  // loop without it (crane adaptation-loop: the limit cycle it removes).
  bool payload_notch = true;
  // Not in the paper: the dynamic compensator's input is the load pressure less the static load
  // pressure that the estimator's payload model expects at the measured pose (with the payload
  // scale). The boom's moment changes as the crane moves, so the load pressure ramps through a
  // motion, and the bandpass turns a ramp r into a steady 2 r / omega_f: u_comp biased the main
  // valve for the whole motion, the tip 10-20 mm above the unloaded run's (docs/controller.md,
  // "During the motion"). No effect without static_compensation (the model is the estimator's).
  bool dynamic_pressure_model = true;
  // Not in the paper, with dynamic_pressure_model and the position loops: that pressure taken as if
  // gravity were g + a, a the vertical acceleration the modified reference asks of the tip. The
  // static compensation's fade-in lifts the tip ~0.12 m in 2 s (up to 1.8% of g, ~2 bar of p_L),
  // which the bandpass took for the mode: u_comp pushed the main ~0.8 mm ahead of its reference
  // and, through eq. 66 on a valve narrower than Table 6, 1.4 mm (docs/controller.md, "The
  // fade-in's lift").
  bool dynamic_acceleration_model = true;
  // Limits: |u_comp| and |modified - reference| per cylinder (a safety bound
  // on what the compensators may add).
  double u_comp_limit = 0.5;                 // [-]
  double reference_change_limit = 0.05;      // [m]
  // Not in the paper: the static compensator's change of the references is
  // faded in over this long after the first step (minimum-jerk), so that a
  // loaded crane at rest does not see a step of its references, and no valve
  // steps open, when the controller starts [s].
  double static_fade_in_s = 2.0;
  // Not in the paper, and off by default: the static compensation scaled by the compliance the
  // crane has now, from its first mode identified in an excitation window at the start
  // (controller/compensator/stiffness_adaptation.h; docs/controller.md, "Drift after
  // calibration"). On, the static compensation fades in after the window, and the path must start
  // after that.
  StiffnessAdaptationConfig stiffness;
  // Beyond the paper (off in its preset): the feedforward knows of the oil columns' compression
  // (controller/path/oil_compression.h).
  OilCompressionConfig compression;
  InverseActuator inverse = InverseActuator::kTable;

  // Whether the stiffness adaptation acts: it scales the static compensation, which acts through
  // the position loops; without either there is no window, no pulse and no scale.
  bool AdaptsStiffness() const { return stiffness.enabled && static_compensation && position_control; }

  // Valve i's deadband as the controller believes it: Table 6's scaled by deadband_scale.
  Deadband ValveDeadband(int i) const {
    Deadband d = deadband[i];
    d.out *= deadband_scale;
    d.in *= deadband_scale;
    return d;
  }

  // Throws InputError naming the first value out of its range by its scenario key
  // ("controller.kp[1]: -1 is outside [0, 1000] 1/m"; a field no scenario sets by its name).
  // Every path that builds a controller calls it (the controller's constructor included), so
  // no configuration from a file, an option or a study reaches the loop unchecked.
  void Validate() const;
};

}  // namespace crane::controller
