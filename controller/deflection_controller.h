// The control system of Figure 3 at 100 Hz: path control in actuator space
// (trajectory, position feedback, direction-dependent velocity feedforward,
// deadband compensation eq. 66), the static deflection compensator
// (Figure 14) on the main and knuckle references, and the dynamic
// compensator (section 4: load pressure eq. 52 through the adaptive bandpass
// eq. 55-62 at eq. 54's frequency) on the main valve. Each block switches on
// and off on its own; the code path is the same. Setup allocates, Step does
// not. Units: m, s, Pa inside; k_pL per bar as in Table 7.
#pragma once

#include <array>
#include <cmath>
#include <memory>
#include <optional>

#include "controller/compensator/static_compensator.h"
#include "controller/compensator/stiffness_adaptation.h"
#include "controller/controller_config.h"
#include "controller/estimator/estimator.h"
#include "controller/filter/bandpass.h"
#include "controller/filter/frequency_identifier.h"
#include "controller/filter/low_pass.h"
#include "controller/io/crane_io.h"
#include "controller/kinematics/nominal.h"
#include "controller/paper_parameters.h"
#include "controller/path/deadband.h"
#include "controller/path/trajectory.h"

namespace crane::controller {

// Everything one step computed, for logging.
struct ControllerOutput {
  double time = 0.0;
  std::array<double, 3> reference{};           // x_ref [m]
  std::array<double, 3> modified_reference{};  // x-hat_ref [m]
  std::array<double, 3> reference_velocity{};  // [m/s]
  std::array<double, 3> u_ff{}, u_fb{};        // [-]
  double u_comp = 0.0;                         // [-], main valve
  double p_load_bar = 0.0;                     // eq. 52 [bar]
  double omega_f = 0.0;                        // bandpass centre [rad/s]
  double omega_eq54 = 0.0;                     // eq. 54 at the measured x_t [rad/s]
  int frequency_updates = 0;                   // accepted periods of the identification since Reset
  Eigen::Vector2d delta = Eigen::Vector2d::Zero();  // estimated deflection [m], as used
  double payload_kg = NAN;                     // estimated payload (payload adaptation) [kg]
  double payload_target = NAN;                 // payload_kg over the estimator's payload, clamped [-]
  double payload_scale = 1.0;                  // the scale applied to the static compensation [-]
  double stiffness_scale = 1.0;                // the compliance now over the calibration's (stiffness adaptation) [-]
  double edge_scale = 0.0;                     // the valves' learned widening of Table 6 (both ways) [-]
  ValveCommand command;                        // after deadband compensation, in [-1, 1]
};

class DeflectionController {
 public:
  // The controller on its own nominal crane (controller/kinematics/nominal.h),
  // whatever the plant is: how every run builds it. `estimator` must outlive
  // the controller; required if static compensation is on.
  DeflectionController(const ControllerConfig& config, const DeflectionEstimator* estimator)
      : DeflectionController(config, controller::NominalGeometry(), estimator) {}
  // The same on another belief about the crane (studies of a mis-modelled controller).
  DeflectionController(const ControllerConfig& config, const kinematics::CraneGeometry& geometry,
                       const DeflectionEstimator* estimator);

  // The path to follow (position control); before its start it holds its start.
  void SetPath(const Trajectory& path) { path_ = path; }
  void Reset();

  // One 10 ms step from the sensors; the command is in the result.
  const ControllerOutput& Step(const CraneState& state);

  const ControllerConfig& config() const { return config_; }

  const StiffnessAdaptation& stiffness() const { return stiffness_; }

  // Opens the payload adaptation's loop: the scale is held at `scale` whatever the estimate
  // says; NaN adapts again from there. For the loop's analysis (studies/adaptation_loop.h).
  void HoldPayloadScale(double scale) { held_scale_ = scale; }

 private:
  // Cylinder i's integral for one step at error e [m] and reference velocity [m/s]; `after_path`:
  // within integral_settle_window of the path's end; `settles`: the path or the static
  // compensation's fade-in has just ended (integral_preload).
  void StepIntegral(int i, double e, double velocity, bool path_moves, bool after_path, bool settles);
  // Valve i's deadband as the controller believes it now: the configuration's with the learned edges.
  Deadband BelievedDeadband(int i) const;
  // The valves' widening from one step of valve i: its cylinder's error e [m], its reference's
  // velocity [m/s] and its command v before eq. 66, at rate (deadband_adaptation_rate, or
  // deadband_fade_in_rate in the fade-in, where it only widens).
  void StepEdge(int i, double e, double velocity, double v, double rate, bool widen_only);

  ControllerConfig config_;
  kinematics::CraneGeometry geometry_;
  std::optional<StaticCompensator> compensator_;
  Trajectory path_;
  AdaptiveBandpass bandpass_;
  AdaptiveBandpass dynamic_bandpass_;  // the dynamic compensator's, on p_L less the model's pressure
  Eigen::Vector3d model_pose_ = Eigen::Vector3d::Zero();  // the last step's positions [m]
  bool has_model_pose_ = false;
  double model_pressure_ = 0.0;  // the model's static load pressure's change since the first step [bar]
  std::array<double, 2> reference_tip_z_{};  // the modified reference's rigid tip z, the last two steps [m]
  int reference_tips_ = 0;                   // how many of them are there (0..2)
  FrequencyIdentifier identifier_;
  StiffnessAdaptation stiffness_;
  LowPass p_load_filter_;  // the payload estimate's load pressure [bar]
  OilCompression compression_;
  ControllerOutput out_;
  const DeflectionEstimator* estimator_;
  std::array<double, 3> previous_modified_{};
  std::array<double, 3> integral_{};  // ki times the integrated error [-]
  double edge_scale_ = 0.0;  // the valves' learned widening of their deadbands [-]
  bool has_previous_ = false;
  bool was_moving_ = false;  // the path moved at the last step
  bool fade_ended_ = false;  // the static compensation's fade-in has ended
  double payload_scale_ = 1.0;    // the scale applied (payload adaptation) [-]
  bool payload_scale_primed_ = false;
  double held_scale_ = NAN;       // HoldPayloadScale's, NaN: not held
  double first_time_ = NAN;       // time of the first step since Reset [s]
};

}  // namespace crane::controller
