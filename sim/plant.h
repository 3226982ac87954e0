// The plant of one run, built from its spec (scenario/run_spec.h) in one
// place: lockstep, batches and the virtual ECU all use it.
#pragma once

#include <mujoco/mujoco.h>

#include "scenario/run_spec.h"
#include "sim/model.h"

namespace crane::sim {

using scenario::ModelOverrides;
using scenario::RunSpec;

// The spec's model overrides on a compiled model (m is the run's own copy).
void ApplyModelOverrides(mjModel* m, const CraneModel& crane, const ModelOverrides& overrides);
// The plant of one run, as lockstep and the virtual ECU both build it: the
// payload on, the unloaded static tip at the path's end measured first
// (what a deflection is measured from, returned [m]), then the loaded crane
// at rest at the path's start, held by its hydraulics, at time 0.
double PreparePlant(mjModel* m, mjData* d, const CraneModel& crane, const RunSpec& spec);

}  // namespace crane::sim
