#include "plugins/hydraulic_plugins.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "kinematics/linkage_table.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_config.h"
#include "plugins/plant_linkage.h"

namespace crane::plugins {
namespace {

using hydraulics::CircuitState;

CircuitState ReadState(const mjData* d, int adr) {
  return {d->act[adr], d->act[adr + 1], d->act[adr + 2], d->act[adr + 3]};
}

void WriteState(mjData* d, int adr, const CircuitState& x) {
  d->act[adr] = x.spool;
  d->act[adr + 1] = x.spool_rate;
  d->act[adr + 2] = x.p_a;
  d->act[adr + 3] = x.p_b;
}

double Command(const mjData* d, int actuator) {
  const double u = d->ctrl[actuator];
  return std::isfinite(u) ? std::clamp(u, -1.0, 1.0) : 0.0;  // a NaN command is treated as neutral
}

std::string ActuatorName(const mjModel* m, int a) {
  const char* n = m->names + m->name_actuatoradr[a];
  return *n ? fmt::format("'{}'", n) : fmt::format("{}", a);
}

// The actuators and sensors that reference a plugin instance.
struct Users {
  std::vector<int> actuators, sensors;
};
Users FindUsers(const mjModel* m, int instance) {
  Users u;
  for (int i = 0; i < m->nu; ++i)
    if (m->actuator_plugin[i] == instance) u.actuators.push_back(i);
  for (int i = 0; i < m->nsensor; ++i)
    if (m->sensor_plugin[i] == instance) u.sensors.push_back(i);
  return u;
}

// Slide or hinge joint driven by an actuator, checked.
int DrivenJoint(const Attributes& a, const mjModel* m, int actuator, int type) {
  if (m->actuator_trntype[actuator] != mjTRN_JOINT) {
    a.Fail(fmt::format("actuator {} must act on a joint", ActuatorName(m, actuator)));
  }
  const int j = m->actuator_trnid[2 * actuator];
  if (m->jnt_type[j] != type) {
    a.Fail(fmt::format("actuator {} must act on a {} joint", ActuatorName(m, actuator),
                       type == mjJNT_HINGE ? "hinge" : "slide"));
  }
  if (m->actuator_gear[6 * actuator] != 1.0) a.Fail(fmt::format("actuator {} needs gear 1", ActuatorName(m, actuator)));
  return j;
}

void CheckActdim(const Attributes& a, const mjModel* m, int actuator, int expected) {
  if (m->actuator_actnum[actuator] != expected) {
    a.Fail(fmt::format("actuator {} needs actdim=\"{}\" (has {})", ActuatorName(m, actuator), expected,
                       m->actuator_actnum[actuator]));
  }
}

// The attributes both circuits have: fluid, supply, valve, counterbalance valve, sub-steps.
template <class Circuit>
void ReadSharedCircuit(const Attributes& a, Circuit& p) {
  p.fluid = ReadFluid(a);
  p.supply = ReadSupply(a);
  p.valve = ReadValve(a);
  p.counterbalance = ReadCounterbalance(a);
  p.substeps = ReadSubsteps(a);
}

//---------------------------------------------------------------------------- cylinder

class CylinderPlugin {
 public:
  static std::vector<const char*> AttributeNames() {
    auto names = SharedHydraulicAttributes();
    for (const char* n : {"linkage", "bore", "rod", "dead_volume_a", "dead_volume_b", "coulomb", "viscous",
                          "coulomb_velocity"})
      names.push_back(n);
    return names;
  }

  static std::unique_ptr<CylinderPlugin> Create(const mjModel* m, int instance) {
    const Attributes a(m, instance, kCylinderPlugin);
    hydraulics::CylinderCircuitParams p;
    ReadSharedCircuit(a, p);
    // The linkage's numbers are the MJCF's (plugins/plant_linkage.h).
    const std::string name = a.Name("linkage");
    PlantLinkage linkage;
    try {
      linkage = ReadPlantLinkage(m, name);
    } catch (const InputError& e) {
      a.Fail(fmt::format("linkage '{}': {}", name, e.what()));
    }
    auto& c = p.cylinder;
    c.bore = a.Number("bore", Positive("m", 2.0));
    c.rod = a.Number("rod", Positive("m", 2.0));
    if (!(c.rod < c.bore)) a.Fail(fmt::format("rod diameter {} m must be smaller than the bore {} m", c.rod, c.bore));
    c.stroke = linkage.range.max_position - linkage.range.min_position;
    c.dead_volume_a = a.Number("dead_volume_a", Positive("m^3", 1.0));
    c.dead_volume_b = a.Number("dead_volume_b", Positive("m^3", 1.0));
    c.coulomb = a.Number("coulomb", NonNegative("N", 1e7));
    c.viscous = a.Number("viscous", NonNegative("N s/m", 1e8));
    c.coulomb_velocity = a.Number("coulomb_velocity", Positive("m/s", 1.0));

    const Users users = FindUsers(m, instance);
    if (users.actuators.size() != 1) {
      a.Fail(fmt::format("needs exactly one actuator, {} reference it", users.actuators.size()));
    }
    const int act = users.actuators[0];
    const int joint = DrivenJoint(a, m, act, mjJNT_HINGE);
    CheckActdim(a, m, act, hydraulics::kCircuitStateSize);
    if (joint != mj_name2id(m, mjOBJ_JOINT, name.c_str())) {
      a.Fail(fmt::format("actuator {} drives joint '{}', not the linkage's joint '{}'", ActuatorName(m, act),
                         m->names + m->name_jntadr[joint], name));
    }
    // Tabulate the linkage slightly past the stroke so that a joint leaning
    // on its stop still has a lever arm.
    const double margin = 0.01;
    std::optional<kinematics::LinkageTable> table;
    try {
      table.emplace(linkage.layout.lengths, linkage.pin_min() - margin, linkage.pin_max() + margin);
    } catch (const std::invalid_argument& e) {
      a.Fail(fmt::format("linkage '{}' cannot close {} m past its stops: {}", name, margin, e.what()));
    }
    return std::unique_ptr<CylinderPlugin>(new CylinderPlugin(
        p, std::move(*table), linkage.pin_min(), linkage.range.reference_length, act, m->jnt_qposadr[joint],
        m->jnt_dofadr[joint], m->actuator_actadr[act], users.sensors));
  }

  // Piston position from the retracted stop [m], its velocity [m/s] and the lever arm dL/dtheta [m/rad].
  struct Motion {
    double s, v, arm, pin;
  };
  Motion MotionOf(const mjData* d) const {
    // The sensor and the actuator callbacks of one mj_forward see the same
    // qpos: the table is evaluated once for both (the instance is this
    // mjData's own, so the cache is too).
    const double q = d->qpos[qpos_];
    if (q != cached_q_) {
      table_.Eval(q, cached_pin_, cached_arm_);
      cached_q_ = q;
    }
    return {cached_pin_ - pin_retracted_, cached_arm_ * d->qvel[dof_], cached_arm_, cached_pin_};
  }

  void Compute(const mjModel* m, mjData* d, int capability) const {
    const CircuitState x = ReadState(d, act_);
    const Motion k = MotionOf(d);
    if (capability & mjPLUGIN_ACTUATOR) {
      d->actuator_force[actuator_] = hydraulics::CylinderForce(params_, x, k.v) * k.arm;
    }
    if (capability & mjPLUGIN_SENSOR) {
      for (int s : sensors_) {
        mjtNum* out = d->sensordata + m->sensor_adr[s];
        out[0] = k.pin - reference_length_;
        out[1] = x.p_a;
        out[2] = x.p_b;
      }
    }
  }

  void Advance(const mjModel* m, mjData* d) const {
    // qpos and qvel are already at the end of the step: the oil sees the
    // velocity the mechanics will carry on with (semi-implicit coupling).
    CircuitState x = ReadState(d, act_);
    const Motion k = MotionOf(d);
    hydraulics::StepCylinder(params_, x, Command(d, actuator_), k.s, k.v, m->opt.timestep);
    WriteState(d, act_, x);
  }

  void ActDot(mjData* d) const {
    for (int i = 0; i < hydraulics::kCircuitStateSize; ++i) d->act_dot[act_ + i] = 0.0;  // advanced by Advance
  }

  const hydraulics::CylinderCircuitParams& params() const { return params_; }

  void Hold(mjData* d, double torque, double p_b) const {
    const Motion k = MotionOf(d);
    WriteState(d, act_, hydraulics::CylinderRestState(params_, torque / k.arm, p_b));
  }

 private:
  CylinderPlugin(hydraulics::CylinderCircuitParams p, kinematics::LinkageTable table, double pin_retracted,
                 double reference_length, int actuator, int qpos, int dof, int act, std::vector<int> sensors)
      : params_(p), table_(std::move(table)), pin_retracted_(pin_retracted), reference_length_(reference_length),
        actuator_(actuator), qpos_(qpos), dof_(dof), act_(act), sensors_(std::move(sensors)) {}

  hydraulics::CylinderCircuitParams params_;
  kinematics::LinkageTable table_;
  mutable double cached_q_ = NAN, cached_pin_ = 0.0, cached_arm_ = 0.0;  // [rad], [m], [m/rad]
  double pin_retracted_, reference_length_;
  int actuator_, qpos_, dof_, act_;
  std::vector<int> sensors_;
};

//---------------------------------------------------------------------------- telescope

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
        a.Fail(fmt::format("cylinder {}: rod diameter {} m must be smaller than the bore {} m", i + 1, rod[i], bore[i]));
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
      for (int i = 0; i < 4; ++i) d->actuator_force[acts_[i]] = hydraulics::TelescopeForce(params_, x, i, d->qvel[dofs_[i]]);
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

//---------------------------------------------------------------------------- registration

// Attribute name lists must outlive the registration (MuJoCo keeps the pointers).
template <class P>
const std::vector<const char*>& Names() {
  static const std::vector<const char*> names = P::AttributeNames();
  return names;
}

template <class P>
void Register(const char* name) {
  if (mjp_getPlugin(name, nullptr) != nullptr) return;
  mjpPlugin plugin;
  mjp_defaultPlugin(&plugin);
  plugin.name = name;
  plugin.capabilityflags |= mjPLUGIN_ACTUATOR | mjPLUGIN_SENSOR;
  plugin.needstage = mjSTAGE_POS;  // the sensor reads qpos and act only
  plugin.nattribute = static_cast<int>(Names<P>().size());
  plugin.attributes = Names<P>().data();
  plugin.nstate = +[](const mjModel*, int) { return 0; };
  plugin.nsensordata = +[](const mjModel*, int, int) { return 3; };
  plugin.init = +[](const mjModel* m, mjData* d, int instance) {
    try {
      d->plugin_data[instance] = reinterpret_cast<uintptr_t>(P::Create(m, instance).release());
      return 0;
    } catch (const std::exception& e) {
      mju_warning("%s", e.what());
      return -1;
    }
  };
  plugin.destroy = +[](mjData* d, int instance) {
    delete reinterpret_cast<P*>(d->plugin_data[instance]);
    d->plugin_data[instance] = 0;
  };
  plugin.reset = +[](const mjModel*, mjtNum*, void*, int) {};  // no plugin state: act is reset by MuJoCo
  plugin.compute = +[](const mjModel* m, mjData* d, int instance, int capability) {
    reinterpret_cast<const P*>(d->plugin_data[instance])->Compute(m, d, capability);
  };
  plugin.advance = +[](const mjModel* m, mjData* d, int instance) {
    reinterpret_cast<const P*>(d->plugin_data[instance])->Advance(m, d);
  };
  plugin.actuator_act_dot = +[](const mjModel*, mjData* d, int instance) {
    reinterpret_cast<const P*>(d->plugin_data[instance])->ActDot(d);
  };
  mjp_registerPlugin(&plugin);
}

template <class P>
const P* PluginOf(const mjModel* m, const mjData* d, int actuator, const char* name) {
  if (actuator < 0 || actuator >= m->nu) return nullptr;
  const int instance = m->actuator_plugin[actuator];
  if (instance < 0) return nullptr;
  const mjpPlugin* p = mjp_getPluginAtSlot(m->plugin[instance]);
  if (p == nullptr || std::string(p->name) != name) return nullptr;
  return reinterpret_cast<const P*>(d->plugin_data[instance]);
}

}  // namespace

void RegisterHydraulicPlugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    Register<CylinderPlugin>(kCylinderPlugin);
    Register<TelescopePlugin>(kTelescopePlugin);
  });
}

bool HoldCylinder(const mjModel* m, mjData* d, int actuator, double force, double p_b) {
  const auto* p = PluginOf<CylinderPlugin>(m, d, actuator, kCylinderPlugin);
  if (p == nullptr) return false;
  p->Hold(d, force, p_b);
  return true;
}

bool HoldTelescope(const mjModel* m, mjData* d, int first_actuator, const std::array<double, 4>& forces, double p_b) {
  const auto* p = PluginOf<TelescopePlugin>(m, d, first_actuator, kTelescopePlugin);
  if (p == nullptr || p->first_actuator() != first_actuator) return false;
  p->Hold(d, forces, p_b);
  return true;
}

const hydraulics::CylinderCircuitParams* CylinderCircuitOf(const mjModel* m, const mjData* d, int actuator) {
  const auto* p = PluginOf<CylinderPlugin>(m, d, actuator, kCylinderPlugin);
  return p ? &p->params() : nullptr;
}

const hydraulics::TelescopeCircuitParams* TelescopeCircuitOf(const mjModel* m, const mjData* d, int first_actuator) {
  const auto* p = PluginOf<TelescopePlugin>(m, d, first_actuator, kTelescopePlugin);
  return p && p->first_actuator() == first_actuator ? &p->params() : nullptr;
}

}  // namespace crane::plugins
