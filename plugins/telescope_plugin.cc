// crane.telescope (plugins/hydraulic_plugins.h): the telescopic circuit driving the four stage
// joints, one actuator each, its state on the first; the position sensor's x_t is eq. 1's.
#include <array>
#include <fmt/format.h>
#include <memory>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "plugins/actuator_plugin.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_config.h"
#include "plugins/hydraulic_plugins.h"
#include "plugins/plant_linkage.h"

namespace crane::plugins {
namespace {

using namespace detail;  // the state in act, the command, the users, the registration

class TelescopePlugin {
 public:
  static std::vector<const char*> AttributeNames() {
    auto names = SharedHydraulicAttributes();
    for (const char* n : {"bore", "rod", "viscous", "line_volume_a", "line_volume_b", "recirculation_flow",
                          "recirculation_dp", "tip_site"})
      names.push_back(n);
    return names;
  }

  static std::unique_ptr<TelescopePlugin> Create(const mjModel* m, int instance) {
    const Attributes a(m, instance, kTelescopePlugin);
    hydraulics::TelescopeCircuitParams p;
    ReadSharedCircuit(a, p);
    const auto bore = a.Numbers<4>("bore", Positive("m", 2.0));
    const auto rod = a.Numbers<4>("rod", Positive("m", 2.0));
    const auto viscous = a.Numbers<4>("viscous", NonNegative("N s/m", 1e8));
    for (int i = 0; i < 4; ++i) {
      if (!(rod[i] < bore[i])) {
        a.Fail(
            fmt::format("cylinder {}: rod diameter {} m must be smaller than the bore {} m", i + 1, rod[i], bore[i]));
      }
      auto& c = p.cylinders[i];
      c.bore = bore[i];
      c.rod = rod[i];
      c.viscous = viscous[i];
    }
    p.line_volume_a = a.Number("line_volume_a", Positive("m^3", 1.0));
    p.line_volume_b = a.Number("line_volume_b", Positive("m^3", 1.0));
    p.recirculation_flow = a.Number("recirculation_flow", Positive("m^3/s", 1.0));
    p.recirculation_dp = a.Number("recirculation_dp", Positive("Pa", 1e8));
    const std::string tip = a.Name("tip_site");

    const Users users = FindUsers(m, instance);
    if (users.actuators.size() != 4) {
      a.Fail(fmt::format("needs four actuators (one per stage), {} reference it", users.actuators.size()));
    }
    std::array<int, 4> acts{}, qpos{}, dofs{};
    for (int i = 0; i < 4; ++i) {
      acts[i] = users.actuators[i];
      const int j = DrivenJoint(a, m, acts[i], mjJNT_SLIDE);
      CheckActdim(a, m, acts[i], i == 0 ? hydraulics::kCircuitStateSize : 0);
      qpos[i] = m->jnt_qposadr[j];
      dofs[i] = m->jnt_dofadr[j];
      // The stage's stroke is its joint's range, the one place it is written.
      try {
        p.cylinders[i].stroke = StageStroke(m, j);
      } catch (const InputError& e) {
        a.Fail(e.what());
      }
    }
    // The position sensor reads x_t = the telescope's zero + the four stages (eq. 1); the zero is
    // the tip site's distance from the first stage's origin, every stage retracted.
    double retracted = 0.0;
    try {
      retracted = TelescopeZero(m, m->jnt_bodyid[m->actuator_trnid[2 * acts[0]]], tip);
    } catch (const InputError& e) {
      a.Fail(e.what());
    }
    return std::unique_ptr<TelescopePlugin>(
        new TelescopePlugin(p, retracted, acts, qpos, dofs, m->actuator_actadr[acts[0]], users.sensors));
  }

  void Compute(const mjModel* m, mjData* d, int capability) const {
    const CircuitState x = ReadState(d, act_);
    if (capability & mjPLUGIN_ACTUATOR) {
      for (int i = 0; i < 4; ++i)
        d->actuator_force[acts_[i]] = hydraulics::TelescopeForce(params_, x, i, d->qvel[dofs_[i]]);
    }
    if (capability & mjPLUGIN_SENSOR) {
      double x_t = retracted_;
      for (int i = 0; i < 4; ++i) x_t += d->qpos[qpos_[i]];
      for (int s : sensors_) {
        mjtNum* out = d->sensordata + m->sensor_adr[s];
        out[0] = x_t;
        out[1] = x.p_a;
        out[2] = x.p_b;
      }
    }
  }

  void Advance(const mjModel* m, mjData* d) const {
    CircuitState x = ReadState(d, act_);
    std::array<double, 4> s{}, v{};
    for (int i = 0; i < 4; ++i) {
      s[i] = d->qpos[qpos_[i]];
      v[i] = d->qvel[dofs_[i]];
    }
    hydraulics::StepTelescope(params_, x, Command(d, acts_[0]), s, v, m->opt.timestep);
    WriteState(d, act_, x);
  }

  void ActDot(mjData* d) const {
    for (int i = 0; i < hydraulics::kCircuitStateSize; ++i) d->act_dot[act_ + i] = 0.0;
  }

  void Hold(mjData* d, const std::array<double, 4>& forces, double p_b) const {
    // p_a from the stages that are free to move (least squares, equal weights).
    double num = 0.0, den = 0.0;
    for (int pass = 0; pass < 2 && den == 0.0; ++pass) {
      for (int i = 0; i < 4; ++i) {
        const double s = d->qpos[qpos_[i]];
        const bool on_stop = s <= 1e-6 || s >= params_.cylinders[i].stroke - 1e-6;
        if (pass == 0 && on_stop) continue;
        const double a = params_.cylinders[i].AreaA();
        num += a * (forces[i] + p_b * params_.cylinders[i].AreaB());
        den += a * a;
      }
    }
    CircuitState x;
    x.p_b = p_b;
    x.p_a = num / den;
    WriteState(d, act_, x);
  }

  int first_actuator() const { return acts_[0]; }
  const hydraulics::TelescopeCircuitParams& params() const { return params_; }

 private:
  TelescopePlugin(hydraulics::TelescopeCircuitParams p, double retracted, std::array<int, 4> acts,
                  std::array<int, 4> qpos, std::array<int, 4> dofs, int act, std::vector<int> sensors)
      : params_(p), retracted_(retracted), acts_(acts), qpos_(qpos), dofs_(dofs), act_(act),
        sensors_(std::move(sensors)) {}

  hydraulics::TelescopeCircuitParams params_;
  double retracted_;
  std::array<int, 4> acts_, qpos_, dofs_;
  int act_;
  std::vector<int> sensors_;
};

}  // namespace

void detail::RegisterTelescopePlugin() { Register<TelescopePlugin>(kTelescopePlugin); }

bool HoldTelescope(const mjModel* m, mjData* d, int first_actuator, const std::array<double, 4>& forces, double p_b) {
  const auto* p = PluginOf<TelescopePlugin>(m, d, first_actuator, kTelescopePlugin);
  if (p == nullptr || p->first_actuator() != first_actuator) return false;
  p->Hold(d, forces, p_b);
  return true;
}

const hydraulics::TelescopeCircuitParams* TelescopeCircuitOf(const mjModel* m, const mjData* d, int first_actuator) {
  const auto* p = PluginOf<TelescopePlugin>(m, d, first_actuator, kTelescopePlugin);
  return p && p->first_actuator() == first_actuator ? &p->params() : nullptr;
}

}  // namespace crane::plugins
