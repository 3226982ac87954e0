// What the two hydraulic plugins (crane.cylinder: cylinder_plugin.cc, crane.telescope:
// telescope_plugin.cc) share: their state in mjData.act, the valve command, the actuators and
// sensors on an instance, the joint an actuator drives, the attributes both circuits read, and
// the registration with MuJoCo. Internal to plugins/: the interface is hydraulic_plugins.h.
#pragma once

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_config.h"

namespace crane::plugins::detail {

using hydraulics::CircuitState;

inline CircuitState ReadState(const mjData* d, int adr) {
  return {d->act[adr], d->act[adr + 1], d->act[adr + 2], d->act[adr + 3]};
}

inline void WriteState(mjData* d, int adr, const CircuitState& x) {
  d->act[adr] = x.spool;
  d->act[adr + 1] = x.spool_rate;
  d->act[adr + 2] = x.p_a;
  d->act[adr + 3] = x.p_b;
}

inline double Command(const mjData* d, int actuator) {
  const double u = d->ctrl[actuator];
  return std::isfinite(u) ? std::clamp(u, -1.0, 1.0) : 0.0;  // a NaN command is treated as neutral
}

// The actuator's name for messages ('main'), or its index when it has none.
std::string ActuatorName(const mjModel* m, int a);

// The actuators and sensors that reference a plugin instance.
struct Users {
  std::vector<int> actuators, sensors;
};
Users FindUsers(const mjModel* m, int instance);

// The slide or hinge joint (`type`) an actuator drives, checked (a joint transmission, gear 1):
// a.Fail naming the actuator otherwise.
int DrivenJoint(const Attributes& a, const mjModel* m, int actuator, int type);

// a.Fail unless the actuator has `expected` activations.
void CheckActdim(const Attributes& a, const mjModel* m, int actuator, int expected);

// The attributes both circuits have: fluid, supply, valve, counterbalance valve, sub-steps.
template <class Circuit>
inline void ReadSharedCircuit(const Attributes& a, Circuit& p) {
  p.fluid = ReadFluid(a);
  p.supply = ReadSupply(a);
  p.valve = ReadValve(a);
  p.counterbalance = ReadCounterbalance(a);
  p.substeps = ReadSubsteps(a);
}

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

// Each plugin's registration (its own file); RegisterHydraulicPlugins calls both once.
void RegisterCylinderPlugin();
void RegisterTelescopePlugin();

}  // namespace crane::plugins::detail
