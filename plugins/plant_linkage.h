// The plant's cylinder linkages, as the MJCF gives them. Each linkage NAME is
// three custom numerics beside the joint NAME it drives (mjcf/crane_structure.xml):
//   NAME_linkage       la lb lc ld lf lg [m] and the offset theta~ of eq. 28 [rad] (Figure 8)
//   NAME_linkage_base  direction of Q->P, the cylinder's base pin, in the parent body's plane frame [rad]
//   NAME_cylinder      pin-to-pin length at position-sensor zero, retracted and extended stop
//                      in sensor coordinates [m]
// The boom joint Q is where the joint's body sits in its parent (x, z). Read by
// the cylinder plugin (the physics) and by sim::CraneModel (poses and drawing), so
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

// Throws InputError (plugins/attributes.h) naming the numeric and the value at
// fault: missing, wrong size, out of range, or a linkage that cannot close
// somewhere on its stroke.
PlantLinkage ReadPlantLinkage(const mjModel* m, const std::string& name);

// The telescope's numbers from the MJCF's structure, read by the telescope plugin and by
// sim::PlantGeometry alike (one source each). Both throw InputError naming the joint or site.
// A stage's stroke: its slide joint's range "0 stroke" [m].
double StageStroke(const mjModel* m, int joint);
// The telescope's zero (x_t with every stage retracted, eq. 1) [m]: the site's distance along
// the first stage's x axis from that stage's origin, through the frames of the stages between
// (unrotated, as a telescope's are); the site must lie on the axis.
double TelescopeZero(const mjModel* m, int first_stage_body, const std::string& site);

}  // namespace crane::plugins
