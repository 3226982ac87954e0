// The controller's nominal HMF 2020K4: the paper's tables where it gives
// them, and the choices documented in docs/model.md where it does not. This
// is what the controller believes; the plant's own numbers are in mjcf/ and
// may differ (a study asks what that does).
#pragma once

#include <array>

#include "kinematics/kinematics.h"

namespace crane::controller {

// Table 1: dimensions of Figure 7 [m].
inline constexpr kinematics::DhLengths kTable1{0.250, 1.569, 2.400, 0.070, 2.429, 0.093};

// Table 3, with the offset fitted to Table 4 (minimax over the stroke, docs/model.md).
inline constexpr kinematics::LinkageLengths kMainLinkage{1.473, 1.514, 0.143, 0.490, 0.170, 0.340, 1.29973};
// Not in the paper: the same topology fitted to Table 4's knuckle polynomial,
// rounded to the millimetre (docs/model.md).
inline constexpr kinematics::LinkageLengths kKnuckleLinkage{1.625, 1.649, 0.168, 0.490, 0.218, 0.280, 3.10395};

// Table 4: coefficients p9 ... p0 of eq. 29, x [m] = p(theta [rad]).
inline constexpr std::array<double, 10> kMainPolynomial{
    -8.324e-5, 4.068e-4, -4.087e-4, -1.797e-3, 2.914e-3,
    1.293e-2, -4.794e-2, 2.438e-2, 3.471e-1, 1.291};
inline constexpr std::array<double, 10> kKnucklePolynomial{
    -2.044e-5, -2.996e-4, -1.571e-3, -4.609e-3, -1.045e-2,
    -1.135e-2, 3.451e-3, 1.153e-2, 3.042e-1, 1.923};

// Reference lengths put the laboratory path's start (section 7) on the
// simulation path's start (section 6); end stops keep each linkage in its
// valid range (docs/model.md).
inline constexpr kinematics::CylinderRange kMainCylinder{0.985, 0.060, 0.760};
inline constexpr kinematics::CylinderRange kKnuckleCylinder{1.185, 0.090, 0.800};

// Telescope: x_t of eq. 1 is the distance from the point (l5, -l6) of the
// knuckle boom to the tip along the boom. Retracted it is kTelescopeRetracted;
// the four stages add the strokes h of Table 5.
inline constexpr double kTelescopeRetracted = 1.0;
inline constexpr std::array<double, 4> kTelescopeStrokes{1.885, 1.950, 2.000, 2.100};

// All of the above in one value: the crane the controller plans and
// compensates for.
const kinematics::CraneGeometry& NominalGeometry();

}  // namespace crane::controller
