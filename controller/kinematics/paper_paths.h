// The paper's two paths in the controller's (sensor) coordinates.
#pragma once

#include "controller/kinematics/nominal.h"

namespace crane::controller {

// Section 7, the laboratory path: given in sensor coordinates.
inline constexpr kinematics::CylinderPositions kLabPathStart{0.395, 0.6151, 4.168};
inline constexpr kinematics::CylinderPositions kLabPathEnd{0.4869, 0.6161, 2.015};

// Section 6, the simulation path: given as pin-to-pin lengths [1.38, 1.8, 4] -> [1.43, 1.85, 2].
inline constexpr kinematics::CylinderPositions kSimPathStart{1.38 - kMainCylinder.reference_length,
                                                 1.8 - kKnuckleCylinder.reference_length, 4.0};
inline constexpr kinematics::CylinderPositions kSimPathEnd{1.43 - kMainCylinder.reference_length,
                                               1.85 - kKnuckleCylinder.reference_length, 2.0};

}  // namespace crane::controller
