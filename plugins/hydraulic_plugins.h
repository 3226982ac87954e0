// MuJoCo engine plugins (capability mjPLUGIN_ACTUATOR | mjPLUGIN_SENSOR) that
// drive the crane with the hydraulics of hydraulics/:
//  - "crane.cylinder": one cylinder circuit on a boom hinge. The force acts on
//    the hinge as torque F dL/dtheta through the linkage (controller/kinematics),
//    the cylinder's position is the linkage's pin length. actdim 4.
//  - "crane.telescope": the telescopic circuit driving four slide joints, one
//    actuator each; the state sits on the first of them (actdim 4, the others 0).
// States (spool, spool rate, p_a, p_b) are in mjData.act, so mj_copyData,
// keyframes and resets are exact. A sensor on the same instance reads
// [position (sensor coordinates) m, p_a Pa, p_b Pa], what a crane's transducers give.
#pragma once

#include <mujoco/mujoco.h>

#include <array>

#include "hydraulics/circuit.h"

namespace crane::plugins {

inline constexpr char kCylinderPlugin[] = "crane.cylinder";
inline constexpr char kTelescopePlugin[] = "crane.telescope";

// Registers both plugins with MuJoCo; safe to call more than once and next to
// the shared library (libcrane_plugins.so) loaded by mj_loadPluginLibrary.
void RegisterHydraulicPlugins();

// For analyses: sets a cylinder actuator's act so that, at rest with the valve
// closed and p_b [Pa] on the b-side, it exerts `force` (actuator space, N m on
// a hinge). Returns false if `actuator` is not a crane.cylinder actuator.
bool HoldCylinder(const mjModel* m, mjData* d, int actuator, double force, double p_b);

// The same for the telescope: forces [N] on its four actuators (in actuator
// order); the shared pressures balance, in the least-squares sense, the stages
// not resting on a stop (all four if every stage rests on one).
bool HoldTelescope(const mjModel* m, mjData* d, int first_actuator, const std::array<double, 4>& forces, double p_b);

// The circuit parameters a plugin instance read from the model (for tests
// and analyses that compare against the hydraulics library); null if
// `actuator` is not that plugin's (for the telescope: its first actuator).
const hydraulics::CylinderCircuitParams* CylinderCircuitOf(const mjModel* m, const mjData* d, int actuator);
const hydraulics::TelescopeCircuitParams* TelescopeCircuitOf(const mjModel* m, const mjData* d, int first_actuator);

}  // namespace crane::plugins
