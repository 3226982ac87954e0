// crane.cylinder (plugins/hydraulic_plugins.h): one valve and cylinder circuit on a boom hinge,
// its force the torque F dL/dtheta through the linkage the MJCF describes (plugins/plant_linkage.h).
#include <cmath>
#include <fmt/format.h>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "kinematics/linkage_table.h"
#include "plugins/actuator_plugin.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_config.h"
#include "plugins/hydraulic_plugins.h"
#include "plugins/plant_linkage.h"

namespace crane::plugins {
namespace {

using namespace detail;  // the state in act, the command, the users, the registration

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

}  // namespace

void detail::RegisterCylinderPlugin() { Register<CylinderPlugin>(kCylinderPlugin); }

bool HoldCylinder(const mjModel* m, mjData* d, int actuator, double force, double p_b) {
  const auto* p = PluginOf<CylinderPlugin>(m, d, actuator, kCylinderPlugin);
  if (p == nullptr) return false;
  p->Hold(d, force, p_b);
  return true;
}

const hydraulics::CylinderCircuitParams* CylinderCircuitOf(const mjModel* m, const mjData* d, int actuator) {
  const auto* p = PluginOf<CylinderPlugin>(m, d, actuator, kCylinderPlugin);
  return p ? &p->params() : nullptr;
}

}  // namespace crane::plugins
