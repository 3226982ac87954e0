// The plant's cylinder linkages, as the MJCF gives them. Each linkage NAME is
// three custom numerics beside the joint NAME it drives (mjcf/crane_structure.xml):
//   NAME_linkage       la lb lc ld lf lg [m] and the offset theta~ of eq. 28 [rad] (Figure 8)
//   NAME_linkage_base  direction of Q->P, the cylinder's base pin, in the parent body's plane frame [rad]
//   NAME_cylinder      pin-to-pin length at position-sensor zero, retracted and extended stop
//                      in sensor coordinates [m]
// The boom joint Q is where the joint's body sits in its parent (x, z). Read by
// the cylinder plugin (the physics) and by sim::Crane (poses and drawing), so
// that both see one crane, and never the controller's nominal one.
#pragma once

#include <mujoco/mujoco.h>

#include <string>

#include "kinematics/linkage.h"
#include "plugins/attributes.h"

namespace crane::plugins {

struct PlantLinkage {
  kinematics::LinkageLayout layout;
  kinematics::CylinderRange range;
  // Pin-to-pin lengths at the stops [m].
  double pin_min() const { return range.reference_length + range.min_position; }
  double pin_max() const { return range.reference_length + range.max_position; }
};

// Throws ConfigError (plugins/attributes.h) naming the numeric and the value at
// fault: missing, wrong size, out of range, or a linkage that cannot close
// somewhere on its stroke.
PlantLinkage ReadPlantLinkage(const mjModel* m, const std::string& name);

}  // namespace crane::plugins
