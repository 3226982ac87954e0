#include "sim/sim_crane.h"

#include <cmath>
#include <fmt/format.h>

namespace crane::sim {

using controller::IoStatus;

SimulatedCrane::SimulatedCrane(const mjModel* m, mjData* d, const CraneModel& crane) : m_(m), d_(d), crane_(crane) {
  if (!crane.hydraulic()) throw InputError("the simulated crane needs the hydraulic model (mjcf/crane.xml)");
  // mj_step1 / mj_step2 split: sensors are current when read, ctrl set between.
  mj_step1(m_, d_);
}

SimulatedCrane::SimulatedCrane(const mjModel* m, mjData* d, const CraneModel& crane, const scenario::RunSpec& spec)
    : SimulatedCrane(m, d, crane) {
  SetLoadImpulses(spec.impulses);
  SetSensors(spec.sensors);
}

void SimulatedCrane::SetSensors(const scenario::SensorSpec& spec) {
  sensors_.reset();
  if (spec.Ideal()) return;
  sensors_.emplace(spec, m_->opt.timestep);
  controller::CraneState now;
  Readings(now);  // the crane as it stands: the readings before any delay has passed
  sensors_->Record(now);
}

void SimulatedCrane::SetLoadImpulse(double from, double to, double force) {
  impulse_from_ = from;
  impulse_to_ = to;
  impulse_force_ = force;
}

void SimulatedCrane::SetLoadImpulses(std::vector<Impulse> impulses) {
  impulses_ = std::move(impulses);
  next_impulse_ = 0;
}

IoStatus SimulatedCrane::DoRead(double time, double, controller::CraneState& state) {
  while (next_impulse_ < impulses_.size() && impulses_[next_impulse_].time <= time + 1e-9) {
    const auto& i = impulses_[next_impulse_++];
    SetLoadImpulse(i.time, i.time + i.duration, i.force);
  }
  const double h = m_->opt.timestep;
  const int body = crane_.payload_body();
  while (d_->time < time - 0.5 * h) {
    const bool pushing = d_->time >= impulse_from_ - 0.5 * h && d_->time < impulse_to_ - 0.5 * h;
    d_->xfrc_applied[6 * body + 2] = pushing ? impulse_force_ : 0.0;
    mj_step2(m_, d_);
    mj_step1(m_, d_);
    if (observer_) observer_(m_, d_);
    if (sensors_ && sensors_->delay_steps() > 0) {
      controller::CraneState e;
      if (!Exact(time, e)) return IoStatus::kFault;
      sensors_->Record(e);
    }
    for (int w = 0; w < mjNWARNING; ++w) {
      if (d_->warning[w].number > 0) {
        Fail(fmt::format("MuJoCo warning {} at t = {:.3f} s (the simulation diverged)", w, d_->time), time);
        return IoStatus::kFault;
      }
    }
  }
  state.time = d_->time;
  if (!Exact(time, state)) return IoStatus::kFault;
  if (sensors_) {
    if (sensors_->delay_steps() == 0) sensors_->Record(state);
    sensors_->Measure(state);  // what the controller sees
  }
  return IoStatus::kOk;
}

void SimulatedCrane::Readings(controller::CraneState& state) const {
  for (int i = 0; i < 3; ++i) {
    const auto r = crane_.Reading(m_, d_, i);
    state.position[i] = r.position;
    state.p_a[i] = r.p_a;
    state.p_b[i] = r.p_b;
  }
}

bool SimulatedCrane::Exact(double time, controller::CraneState& state) {
  Readings(state);
  const auto& g = crane_.geometry();
  const double lo[3] = {g.main_range.min_position, g.knuckle_range.min_position, g.telescope_retracted};
  const double hi[3] = {g.main_range.max_position, g.knuckle_range.max_position, g.TelescopeMax()};
  static const char* names[3] = {"main", "knuckle", "telescope"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(state.position[i]) || !std::isfinite(state.p_a[i]) || !std::isfinite(state.p_b[i])) {
      Fail(fmt::format("{} sensor not finite at t = {:.3f} s", names[i], d_->time), time);
      return false;
    }
    // A cylinder pressed 5 mm or more past its stop: the simulation is not to be trusted.
    if (state.position[i] < lo[i] - 5e-3 || state.position[i] > hi[i] + 5e-3) {
      Fail(fmt::format("{} cylinder at {:.4f} m, past its stop [{}, {}] at t = {:.3f} s", names[i], state.position[i],
                       lo[i], hi[i], d_->time),
           time);
      return false;
    }
  }
  return true;
}

IoStatus SimulatedCrane::DoWrite(double, double, const controller::ValveCommand& command) {
  const auto& a = crane_.actuators();
  d_->ctrl[a[0]] = command.u[0];
  d_->ctrl[a[1]] = command.u[1];
  for (int i = 2; i < 6; ++i) d_->ctrl[a[i]] = command.u[2];  // one telescope valve
  return IoStatus::kOk;
}

}  // namespace crane::sim
