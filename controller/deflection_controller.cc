#include "controller/deflection_controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "controller/filter/tip_frequency.h"
#include "controller/load_pressure.h"

namespace crane::controller {

namespace {
constexpr double kMaxReferenceAcceleration = 0.1 * kGravity;  // [m/s^2]
}  // namespace

DeflectionController::DeflectionController(const ControllerConfig& config, const kinematics::CraneGeometry& geometry,
                                           const DeflectionEstimator* estimator)
    : config_(config), geometry_(geometry), bandpass_(kControlPeriod), dynamic_bandpass_(kControlPeriod),
      identifier_(kControlPeriod, config.identification), stiffness_(config.stiffness),
      p_load_filter_(kControlPeriod, config.payload_filter_s), compression_(kControlPeriod, config.compression),
      estimator_(estimator) {
  config_.Validate();  // whoever built the configuration (a file, an option, a study)
  if (estimator) compensator_.emplace(geometry, *estimator, config.inverse);
  if (config_.static_compensation && !compensator_) {
    throw std::invalid_argument("static compensation needs a deflection estimator");
  }
  if (config_.static_compensation && config_.payload_adaptation && !estimator->payload_model()) {
    throw std::invalid_argument("payload adaptation needs an estimator with a payload model (crane train)");
  }
}

void DeflectionController::Reset() {
  bandpass_.Reset();
  dynamic_bandpass_.Reset();
  has_model_pose_ = false;
  model_pressure_ = 0.0;
  reference_tips_ = 0;
  identifier_.Reset();
  stiffness_.Reset();
  compression_.Reset();
  has_previous_ = false;
  p_load_filter_.Reset();
  payload_scale_primed_ = false;
  payload_scale_ = 1.0;
  held_scale_ = NAN;
  first_time_ = NAN;
  integral_ = {};
  edge_scale_ = 0.0;
  was_moving_ = false;
  fade_ended_ = false;
  out_ = ControllerOutput{};
}

const ControllerOutput& DeflectionController::Step(const CraneState& s) {
  const auto& c = config_;
  out_.time = s.time;
  const PathSample ref = path_.Sample(s.time);
  out_.reference = ref.position;
  out_.reference_velocity = ref.velocity;
  out_.modified_reference = ref.position;
  std::array<double, 3> velocity = ref.velocity;
  if (std::isnan(first_time_)) first_time_ = s.time;
  const double since_start = s.time - first_time_;
  // The stiffness adaptation's excitation window: it identifies the mode, the compensators wait.
  // Without the position loops a pulse would move the boom for good (ControllerConfig::AdaptsStiffness).
  const bool adapting = c.AdaptsStiffness() && estimator_;
  const bool window = adapting && stiffness_.InWindow(since_start);

  // Load pressure (eq. 52) and the bandpass (eq. 54-62) on it: the dynamic compensator's
  // input, and what the payload adaptation takes out.
  out_.p_load_bar = LoadPressureBar(s.p_a[kMain], s.p_b[kMain], c.main_area_ratio);
  out_.omega_eq54 = EstimatedTipFrequency(s.position[kTelescope]);              // eq. 54
  out_.omega_f = c.frequency_identification ? identifier_.Step(out_.p_load_bar, out_.omega_eq54)  // not in the paper
                                            : out_.omega_eq54;                  // eq. 58
  out_.frequency_updates = identifier_.updates();
  const double band = bandpass_.Step(out_.p_load_bar, out_.omega_f);             // eq. 59-62
  // For the payload estimate: the load pressure less its bandpassed part (a notch at the first
  // mode: the bandpass has gain 1 and no phase at omega_f), low-passed.
  const double p_load_filtered = p_load_filter_.Step(out_.p_load_bar - (c.payload_notch ? band : 0.0));
  out_.payload_kg = out_.payload_target = NAN;
  if (c.payload_adaptation && estimator_ && estimator_->payload_model()) {
    const auto& pm = *estimator_->payload_model();
    out_.payload_kg = pm.Payload(Eigen::Vector3d(s.position[0], s.position[1], s.position[2]), p_load_filtered);
    const double target = std::clamp(out_.payload_kg / pm.payload_kg, 0.0, 1.5);
    out_.payload_target = target;
    const bool resting = std::abs(ref.velocity[0]) < kMovingReference &&
                         std::abs(ref.velocity[1]) < kMovingReference && std::abs(ref.velocity[2]) < kMovingReference;
    if (std::isfinite(held_scale_)) {
      payload_scale_ = held_scale_;  // the loop opened
      payload_scale_primed_ = true;
    } else if (!payload_scale_primed_) {
      payload_scale_ = target;  // the crane at rest when the controller starts
      payload_scale_primed_ = true;
    } else if (resting && std::abs(band) <= c.payload_quiet_band) {
      const double step = c.payload_rate * kControlPeriod;
      payload_scale_ += std::clamp(target - payload_scale_, -step, step);
    }
  }
  const double scale = c.payload_adaptation && payload_scale_primed_ ? payload_scale_ : 1.0;
  out_.payload_scale = scale;
  if (adapting) {
    // The payload the mode carries now, as the controller believes it (the estimator's without adaptation).
    const auto& pm = estimator_->payload_model();
    const double m0 = pm ? pm->payload_kg : NAN;
    stiffness_.Step(since_start, out_.p_load_bar, out_.omega_eq54, scale * m0, m0);
  }
  out_.stiffness_scale = stiffness_.scale();

  // Static compensator: modified main and knuckle references, faded in after the excitation window.
  const bool compensates = c.static_compensation && compensator_;
  const double fade_start = adapting ? c.stiffness.window_s : 0.0;
  out_.delta.setZero();
  if (compensates) {
    const auto r =
        compensator_->Modify({ref.position[0], ref.position[1], ref.position[2]}, scale * out_.stiffness_scale);
    out_.delta = r.delta;
    if (r.ok) {
      const double lim = c.reference_change_limit;
      const double tau = c.static_fade_in_s > 0 ? std::clamp((since_start - fade_start) / c.static_fade_in_s, 0.0, 1.0)
                                                : (since_start >= fade_start ? 1.0 : 0.0);
      const double fade = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));  // minimum jerk, 0 -> 1
      out_.modified_reference[0] = ref.position[0] + fade * std::clamp(r.modified.x_m - ref.position[0], -lim, lim);
      out_.modified_reference[1] = ref.position[1] + fade * std::clamp(r.modified.x_k - ref.position[1], -lim, lim);
    }
    // Feedforward of the modified reference's own rate.
    if (has_previous_) {
      for (int i = 0; i < 2; ++i) velocity[i] = (out_.modified_reference[i] - previous_modified_[i]) / kControlPeriod;
    }
  }
  previous_modified_ = out_.modified_reference;
  has_previous_ = true;

  // Path control: feedback (with the optional integral) plus direction-dependent feedforward; the
  // feedforward less what the oil's compression moves the cylinder by itself (beyond the paper).
  std::array<double, 2> oil{};
  if (c.compression.enabled && c.position_control) oil = compression_.Step(s.position, s.p_a, s.p_b, velocity);
  std::array<double, 3> u{};
  const bool path_moves = s.time > path_.start() && s.time < path_.end();
  const bool path_ends = !path_moves && was_moving_;  // the first step after it
  was_moving_ = path_moves;
  const bool after_path = s.time >= path_.end() && s.time < path_.end() + c.integral_settle_window;  // settling
  // The static compensation's fade-in has ended (7 mm of knuckle in 2 s on the lab path): the other
  // moment a reference stops a fast change, with the cylinder past it.
  const bool fade_ends = compensates && !fade_ended_ && since_start >= fade_start + c.static_fade_in_s;
  if (fade_ends) fade_ended_ = true;
  std::array<double, 3> error{};  // modified reference - position [m]
  for (int i = 0; i < 3; ++i) {
    if (c.position_control) {
      const double e = error[i] = out_.modified_reference[i] - s.position[i];
      if (c.ki[i] > 0.0) StepIntegral(i, e, velocity[i], path_moves, after_path, path_ends || fade_ends);
      out_.u_fb[i] = c.kp[i] * e + integral_[i];
      const double metered = velocity[i] - (i < 2 ? oil[i] : 0.0);
      out_.u_ff[i] = (velocity[i] >= 0.0 ? c.kff_out[i] : c.kff_in[i]) * metered;
    } else {
      out_.u_fb[i] = out_.u_ff[i] = 0.0;
    }
    u[i] = out_.u_ff[i] + out_.u_fb[i];
  }

  // Dynamic compensator on the main valve.
  // Eq. 57 with the sign that damps: a rising load pressure (the load pulling
  // harder) lowers the boom (docs/model.md, "Dynamic compensator").
  // Beyond the paper: the static load pressure the payload model expects where the crane is
  // taken out of the bandpass's input, so that the motion's slow change of it (a ramp, which the
  // bandpass turns into a steady 2 r / omega_f) does not bias the main valve (docs/controller.md,
  // "During the motion"). Only the estimator has the model: no effect without static compensation.
  // It sums the pose's change only, at each step's payload scale: the scale itself moves at rest
  // (payload adaptation), where a ramp of the model's pressure would bias u_comp just the same.
  double dynamic_band = band;
  if (c.dynamic_compensation && c.dynamic_pressure_model && c.static_compensation && estimator_ &&
      estimator_->payload_model()) {
    const auto& pm = *estimator_->payload_model();
    const Eigen::Vector3d x(s.position[0], s.position[1], s.position[2]);
    const double payload = scale * pm.payload_kg;
    const double p_model = pm.LoadPressure(x, payload);  // the pose's static pressure now [bar]
    if (has_model_pose_) model_pressure_ += p_model - pm.LoadPressure(model_pose_, payload);
    model_pose_ = x;
    has_model_pose_ = true;
    // The load pulls harder while the tip accelerates upward: the model's pressure as if gravity
    // were g + a, a the vertical acceleration of the modified reference's rigid tip (a second
    // difference). The payload alone (its share of the pressure) left half of u_comp's response
    // to the fade-in's lift; the booms' own masses and rotation make up the rest, about as much
    // as the whole load moving with the tip (docs/controller.md, "The fade-in's lift").
    double accelerating = 0.0;
    // Without the position loops the crane does not follow the modified reference.
    const auto tip = c.dynamic_acceleration_model && c.position_control
                         ? kinematics::TipOf(geometry_, {out_.modified_reference[0], out_.modified_reference[1],
                                                         out_.modified_reference[2]})
                         : std::nullopt;
    if (tip) {
      if (reference_tips_ == 2) {
        // Bounded: a reference that jumps (a path set elsewhere) does not accelerate the load. The
        // fade-in's lift peaks at 0.018 g.
        const double a = std::clamp(
            (tip->z - 2.0 * reference_tip_z_[1] + reference_tip_z_[0]) / (kControlPeriod * kControlPeriod),
            -kMaxReferenceAcceleration, kMaxReferenceAcceleration);
        accelerating = p_model * a / kGravity;
      }
      reference_tip_z_ = {reference_tip_z_[1], tip->z};
      reference_tips_ = std::min(reference_tips_ + 1, 2);
    } else {
      reference_tips_ = 0;
    }
    dynamic_band = dynamic_bandpass_.Step(out_.p_load_bar - model_pressure_ - accelerating, out_.omega_f);
  }
  out_.u_comp = c.dynamic_compensation && !window ? std::clamp(-c.k_pl * dynamic_band, -c.u_comp_limit, c.u_comp_limit)
                                                  : 0.0;
  u[kMain] += out_.u_comp + (adapting ? stiffness_.Pulse(since_start) : 0.0);

  // The valves' edges are learned on the path's own motion; in the second half of the static
  // compensation's fade-in (fast, and the loaded crane's alone) a lag only widens them (ControllerConfig).
  const bool learns = path_moves && (fade_ended_ || !compensates);
  const bool fading =
      compensates && !fade_ended_ && since_start >= fade_start + c.deadband_fade_in_from * c.static_fade_in_s;
  for (int i = 0; i < 3; ++i) {
    const double v = std::clamp(u[i], -1.0, 1.0);
    if (c.position_control && (learns || fading)) {
      const double rate = fading ? c.deadband_fade_in_rate[i] : c.deadband_adaptation_rate[i];
      StepEdge(i, error[i], velocity[i], v, rate, fading);
    }
    out_.command.u[i] = std::clamp(c.deadband_compensation ? CompensateDeadband(BelievedDeadband(i), v) : v, -1.0, 1.0);
  }
  out_.edge_scale = edge_scale_;
  return out_;
}

Deadband DeflectionController::BelievedDeadband(int i) const {
  Deadband d = config_.ValveDeadband(i);
  d.out *= 1.0 + edge_scale_;
  d.in *= 1.0 + edge_scale_;
  return d;
}

void DeflectionController::StepEdge(int i, double e, double velocity, double v, double rate, bool widen_only) {
  const auto& c = config_;
  const double deadzone = c.deadband_adaptation_deadzone;
  if (!c.deadband_compensation || rate <= 0.0 || std::abs(velocity) < c.integral_rest_velocity) return;
  if (std::abs(e) >= c.integral_band || std::abs(e) <= deadzone) return;
  const double sign = velocity > 0.0 ? 1.0 : -1.0;
  const Deadband d = c.ValveDeadband(i);
  // Only a valve commanded open in the reference's direction says where that edge is.
  if (v * sign <= d.transition) return;
  const double width = sign > 0.0 ? d.out : -d.in;
  if (width <= 0.0) return;
  const double beyond = e - std::copysign(deadzone, e);
  if (widen_only && sign * beyond < 0.0) return;
  edge_scale_ = std::clamp(edge_scale_ + rate * sign * beyond * kControlPeriod / width, -c.deadband_adaptation_limit,
                           c.deadband_adaptation_limit);
}

void DeflectionController::StepIntegral(int i, double e, double velocity, bool path_moves, bool after_path,
                                        bool settles) {
  const auto& c = config_;
  double& integral = integral_[i];
  if (std::abs(velocity) >= kMovingReference) {
    integral = 0.0;  // a moving reference: the proportional loop and the feedforward track it
    return;
  }
  if (std::abs(e) >= c.integral_band) return;
  // Where the believed valve opens in the error's direction: the preload's and the settling rate's unit.
  const double edge = OpeningCommand(BelievedDeadband(i), c.deadband_compensation, e);
  if (settles && std::abs(e) > c.integral_deadzone) {
    // The path (or the fade-in) has ended with the cylinder off its reference: from zero the
    // integral would need ~u~ / (k_i e) to reach the valve's edge (14 s at 50 um); it starts near
    // the edge instead. Once; then the usual rules (a crossing at rest, a push against the
    // reference's direction in slow motion, resets it). Never less than what it already pushes.
    const double push = std::clamp(c.integral_preload * edge - c.kp[i] * std::abs(e), 0.0, c.integral_limit);
    if (integral * e <= 0.0 || std::abs(integral) < push) integral = std::copysign(push, e);
  }
  // Slow motion is a cylinder's during the path only: before and after it the modified reference
  // still moves a little (the payload adaptation's scale at rest), and the cylinders are at rest.
  const bool rests = !c.integral_in_slow_motion || !path_moves || std::abs(velocity) < c.integral_rest_velocity;
  if (rests ? e * integral < 0.0 : integral * velocity < 0.0) {
    // At rest, the cylinder crossed its reference: what the integral holds pushes it further on (a
    // valve opens sharply past its deadband, the integral winds up while it creeps). In slow
    // motion it holds the valve at its opening edge in the direction of motion, and a crossing is
    // the cylinder catching up; pushing the other way, it is stale.
    integral = 0.0;
  } else if (std::abs(e) > c.integral_deadzone) {
    double rate = c.ki[i] * e;
    if (after_path && c.integral_settle_time[i] > 0.0) {
      // Settling after the path: to the valve's edge within integral_settle_time from wherever.
      const double least = edge / c.integral_settle_time[i];
      if (std::abs(rate) < least) rate = std::copysign(least, e);
    }
    integral = std::clamp(integral + rate * kControlPeriod, -c.integral_limit, c.integral_limit);
  }
}

}  // namespace crane::controller
