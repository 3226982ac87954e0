// Forward and inverse kinematics of the crane in the xz-plane (eq. 1-21) and
// the chain cylinder positions <-> joint angles <-> tip position.
#pragma once

#include <optional>
#include <string>

#include "kinematics/geometry.h"
#include "kinematics/linkage.h"

namespace crane::kinematics {

struct JointState {
  double theta_m;  // main joint angle [rad]
  double theta_k;  // knuckle joint angle [rad]
  double x_t;      // telescope length of eq. 1 [m]
};

struct TipPosition {
  double x;  // [m]
  double z;  // [m]
};

// Cylinder positions in the controller's (sensor) coordinates [m]: main and
// knuckle are pin-to-pin length minus the reference length, x_t is eq. 1's.
struct CylinderPositions {
  double x_m;
  double x_k;
  double x_t;
};

// Everything the kinematics needs, in one value. The polynomials of eq. 29
// are the controller's approximation: a plant's geometry leaves them zero.
struct CraneGeometry {
  DhLengths dh;
  LinkageLayout main;     // in the column's frame
  LinkageLayout knuckle;  // in the main boom's frame (x along theta_m, origin at the main joint)
  std::array<double, 10> main_polynomial;
  std::array<double, 10> knuckle_polynomial;
  CylinderRange main_range;
  CylinderRange knuckle_range;
  double telescope_retracted;
  std::array<double, 4> telescope_strokes;

  double TelescopeMax() const;
};

// Eq. 3-4.
TipPosition ForwardKinematics(const DhLengths& dh, double theta_m, double theta_k, double x_t);

// Eq. 5-21, elbow-up (the smaller theta_k of eq. 11), x_t held; empty when
// the tip is out of reach for that x_t.
std::optional<JointState> InverseKinematics(const DhLengths& dh, TipPosition tip, double x_t);

enum class InverseMethod { kPolynomial, kExact };

// Empty string when every position is inside its stroke, else a message
// naming the value at fault.
std::string CheckStroke(const CraneGeometry& g, const CylinderPositions& x);

double MainPinLength(const CraneGeometry& g, double x_m);
double KnucklePinLength(const CraneGeometry& g, double x_k);

// Actuator kinematics (eq. 22-28 for both linkages).
std::optional<JointState> CylindersToJoints(const CraneGeometry& g, const CylinderPositions& x);

// Inverse actuator kinematics: eq. 29 (Table 4) or the exact inverse.
std::optional<CylinderPositions> JointsToCylinders(const CraneGeometry& g, const JointState& q,
                                                   InverseMethod method);

// Stage extensions [m] that give x_t when the stages extend one after the
// other, stage 1 (in the knuckle boom) first: the order the built-in actuators
// use until the hydraulic circuit decides it (docs/model.md).
std::array<double, 4> TelescopeSequence(const CraneGeometry& g, double x_t);

// Tip of the rigid, unloaded crane for given cylinder positions.
std::optional<TipPosition> TipOf(const CraneGeometry& g, const CylinderPositions& x);

// Largest |eq. 29 - exact inverse| in pin length [m] over both cylinders'
// strokes, sampled at `samples` points each.
double PolynomialInverseMaxError(const CraneGeometry& g, int samples);

}  // namespace crane::kinematics
