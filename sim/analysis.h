// Measurements on the MuJoCo crane that the model check and calibration use:
// static equilibrium at held cylinder positions, the static tip deflection
// under the payload, the first vertical mode, and the geometry check.
#pragma once

#include "sim/model.h"

namespace crane::sim {

struct StaticState {
  kinematics::TipPosition tip;  // [m]
  double flex;                  // flexible joint angle [rad]
};

// Cylinders held exactly at x (every linkage body placed by the kinematics);
// solves the flexible joint and the rope for static equilibrium. Leaves d at
// that state with kinematics done.
StaticState SolveStatic(const mjModel* m, mjData* d, const Crane& c, const kinematics::CylinderPositions& x);

struct Deflection {
  double dx;  // tip x with payload minus without [m]
  double dz;  // tip z with payload minus without [m] (negative: the tip sinks)
};

// Tip with `payload` [kg] minus tip without, at the same cylinder positions.
// Restores the model's payload afterwards.
Deflection StaticDeflection(mjModel* m, mjData* d, const Crane& c, const kinematics::CylinderPositions& x,
                            double payload);

struct Mode {
  double omega;          // undamped natural frequency [rad/s]
  double damping_ratio;  // [-]
  double tip_mass;       // effective mass of the mode at the tip, vertically [kg]
};

// Holds x with the actuators at static equilibrium (servo targets solved for
// the gravity load), linearizes one step and returns the mode that moves the
// tip vertically the most per unit of kinetic energy, below 100 rad/s.
Mode FirstVerticalMode(mjModel* m, mjData* d, const Crane& c, const kinematics::CylinderPositions& x);

// Sets the servo targets so that the actuators hold the present (static)
// state; returns the residual of the force balance [N or N m].
double HoldWithActuators(const mjModel* m, mjData* d, const Crane& c);

struct GeometryCheck {
  double fk_max_error;      // |MuJoCo tip - eq. 1-4, 22-28 tip on `against`| [m], rigid and unloaded
  double pin_max_mismatch;  // largest gap in a linkage pin [m]
  int poses;
};

// n x n x n grid over the plant's three strokes: the simulated tip against the
// kinematics on the geometry `against` (the controller's nominal crane: how far
// its belief is from this plant; the plant's own: whether the MJCF is the
// crane the equations describe).
GeometryCheck CheckGeometry(const mjModel* m, mjData* d, const Crane& c, const kinematics::CraneGeometry& against,
                            int n);

}  // namespace crane::sim
