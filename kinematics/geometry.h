// The crane's geometry as values the equations take (eq. 1-29). No numbers
// here: the plant reads its own from the MJCF (sim::CraneModel, plugins/), the
// controller brings its nominal crane (controller/kinematics/nominal.h).
// Units: metres and radians. Plane: x forward, z up, origin on the slewing
// axis at the column base (the frame of eq. 1-4).
#pragma once

#include <array>

namespace crane::kinematics {

// The dimensions of Figure 7 (Table 1 gives the HMF 2020K4's) [m].
struct DhLengths {
  double l1 = 0, l2 = 0, l3 = 0, l4 = 0, l5 = 0, l6 = 0;
};

// Lengths of a rocker-and-coupler cylinder linkage (Figure 8, eq. 22-28) [m],
// and the offset angle of eq. 28 [rad].
struct LinkageLengths {
  double la, lb, lc, ld, lf, lg;
  double offset;  // theta~ of eq. 28
};

// One cylinder's coordinate and its end stops. The controller's coordinate is
// the position sensor's: pin-to-pin length minus reference_length.
struct CylinderRange {
  double reference_length;  // pin-to-pin length at sensor zero [m]
  double min_position;      // retracted end stop, sensor coordinate [m]
  double max_position;      // extended end stop, sensor coordinate [m]
};

}  // namespace crane::kinematics
