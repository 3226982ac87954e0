// Cylinder linkage of Figure 8: the cylinder (P to R) pushes a rocker (O to R)
// that drives the boom through a coupler (R to S); Q is the boom joint.
// Eq. 22-28 give the joint angle from the pin-to-pin length; eq. 29 and an
// exact numerical inverse give the length from the angle.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>

#include "kinematics/geometry.h"

namespace crane::kinematics {

// Eq. 22-28: joint angle [rad] for a pin-to-pin length [m]; empty where a
// triangle of the linkage cannot close.
std::optional<double> JointAngle(const LinkageLengths& l, double pin_length);

// d(joint angle)/d(pin length) [rad/m] by the derivative of eq. 22-28.
std::optional<double> JointAngleSlope(const LinkageLengths& l, double pin_length);

// Exact inverse of eq. 28 on [lo, hi] (where it is monotonic): the pin length
// [m] whose joint angle is `angle` to 1e-13 rad; empty if outside.
std::optional<double> PinLengthExact(const LinkageLengths& l, double angle, double lo, double hi);

// Eq. 29 with Table 4's coefficients (p9 first).
double PinLengthPolynomial(const std::array<double, 10>& p, double angle);

// Where a linkage sits in its parent body's plane frame: the boom joint Q and
// the direction of Q->P (the cylinder base pin). The linkage is assembled so
// that the angle from QP to QS, counter-clockwise, is theta_d + theta_e.
struct LinkageLayout {
  LinkageLengths lengths;
  Eigen::Vector2d joint;   // Q in the parent frame [m]
  double base_direction;   // angle of Q->P in the parent frame [rad]
};

// Every pin of an assembled linkage in the parent frame [m].
struct LinkagePose {
  Eigen::Vector2d P, O, Q, R, S;
  double joint_angle;  // boom angle from the assembled points [rad]
};

std::optional<LinkagePose> Assemble(const LinkageLayout& layout, double pin_length);

// Angle of S around Q in the child (boom) frame when the joint angle is zero.
double CouplerPinDirection(const LinkageLayout& layout);

}  // namespace crane::kinematics
