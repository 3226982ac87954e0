// The checks both hydraulic plugins make of the actuators on an instance (plugins/actuator_plugin.h).
#include "plugins/actuator_plugin.h"

#include <fmt/format.h>

namespace crane::plugins::detail {

std::string ActuatorName(const mjModel* m, int a) {
  const char* n = m->names + m->name_actuatoradr[a];
  return *n ? fmt::format("'{}'", n) : fmt::format("{}", a);
}

Users FindUsers(const mjModel* m, int instance) {
  Users u;
  for (int i = 0; i < m->nu; ++i)
    if (m->actuator_plugin[i] == instance) u.actuators.push_back(i);
  for (int i = 0; i < m->nsensor; ++i)
    if (m->sensor_plugin[i] == instance) u.sensors.push_back(i);
  return u;
}

int DrivenJoint(const Attributes& a, const mjModel* m, int actuator, int type) {
  if (m->actuator_trntype[actuator] != mjTRN_JOINT) {
    a.Fail(fmt::format("actuator {} must act on a joint", ActuatorName(m, actuator)));
  }
  const int j = m->actuator_trnid[2 * actuator];
  if (m->jnt_type[j] != type) {
    a.Fail(fmt::format("actuator {} must act on a {} joint", ActuatorName(m, actuator),
                       type == mjJNT_HINGE ? "hinge" : "slide"));
  }
  if (m->actuator_gear[6 * actuator] != 1.0) {
    a.Fail(fmt::format("actuator {} needs gear 1", ActuatorName(m, actuator)));
  }
  return j;
}

void CheckActdim(const Attributes& a, const mjModel* m, int actuator, int expected) {
  if (m->actuator_actnum[actuator] != expected) {
    a.Fail(fmt::format("actuator {} needs actdim=\"{}\" (has {})", ActuatorName(m, actuator), expected,
                       m->actuator_actnum[actuator]));
  }
}

}  // namespace crane::plugins::detail
