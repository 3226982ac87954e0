#include "sim/plant.h"

#include "sim/analysis.h"

namespace crane::sim {

void ApplyModelOverrides(mjModel* m, const CraneModel& crane, const ModelOverrides& ov) {
  if (ov.flex_stiffness) m->jnt_stiffness[m->dof_jntid[crane.flex_dof()]] = *ov.flex_stiffness;
  if (ov.flex_damping) m->dof_damping[crane.flex_dof()] = *ov.flex_damping;
  if (ov.telescope_friction) {
    for (int i = 2; i < 6; ++i)
      m->dof_frictionloss[m->jnt_dofadr[m->actuator_trnid[2 * crane.actuators()[i]]]] = *ov.telescope_friction;
  }
}

double PreparePlant(mjModel* m, mjData* d, const CraneModel& crane, const RunSpec& spec) {
  ApplyModelOverrides(m, crane, spec.overrides);
  crane.SetPayload(m, d, 0.0);
  const double unloaded_tip_z = SolveStatic(m, d, crane, spec.to).tip.z;
  crane.SetPayload(m, d, spec.payload_kg);
  SolveStatic(m, d, crane, spec.from);
  HoldWithActuators(m, d, crane);
  d->time = 0.0;
  return unloaded_tip_z;
}

}  // namespace crane::sim
