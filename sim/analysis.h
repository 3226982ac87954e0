// Measurements on the MuJoCo crane that the model check and calibration use:
// static equilibrium at held cylinder positions, the static tip deflection
// under the payload, the first vertical mode, and the geometry check.
#pragma once

#include <Eigen/Dense>

#include "metrics/deflection.h"
#include "sim/model.h"

namespace crane::sim {

struct StaticState {
  kinematics::TipPosition tip;  // [m]
  double flex;                  // flexible joint angle [rad]
};

// Cylinders held exactly at x (every linkage body placed by the kinematics);
// solves the flexible joint and the rope for static equilibrium. Leaves d at
// that state with kinematics done.
StaticState SolveStatic(const mjModel* m, mjData* d, const CraneModel& c, const kinematics::CylinderPositions& x);

// The equilibrium deflection (metrics/deflection.h: the static solve's metric, crane
// model-check's; the lockstep runs' is the static deflection), with the one sign: positive when
// the payload puts the tip below (z) or inside (x) the unloaded tip [mm].
struct EquilibriumDeflection {
  double x_mm;
  double z_mm;
};

// The tip solved for equilibrium with `payload` [kg] and without, at the same cylinder
// positions. Restores the model's payload afterwards.
EquilibriumDeflection SolveEquilibriumDeflection(mjModel* m, mjData* d, const CraneModel& c,
                                                 const kinematics::CylinderPositions& x, double payload);

struct Mode {
  double omega;          // undamped natural frequency [rad/s]
  double damping_ratio;  // [-]
  double tip_mass;       // effective mass of the mode at the tip, vertically [kg]
};

// Holds x with the actuators at static equilibrium (servo targets solved for
// the gravity load), linearizes one step and returns the mode that moves the
// tip vertically the most per unit of kinetic energy, below 100 rad/s.
Mode FirstVerticalMode(mjModel* m, mjData* d, const CraneModel& c, const kinematics::CylinderPositions& x);

// The mode choice of FirstVerticalMode on any discrete-time eigensystem of step h [s] (eigenvalues,
// and eigenvectors whose first nv entries are the displacement): of the underdamped modes (one of
// each pair) with |s| in [min_omega, 100] rad/s, s = ln(z) / h, the one with the largest share
// |jz v|^2 / (v^H M v), jz the tip's vertical row of the Jacobian (nv). index -1: none.
struct VerticalModeChoice {
  int index = -1;
  double share = -1.0;  // [m^2 / (kg m^2)]: 1 / the mode's effective tip mass
};
VerticalModeChoice MostVerticalMode(const Eigen::VectorXcd& values, const Eigen::MatrixXcd& vectors,
                                    const Eigen::MatrixXd& mass, const Eigen::RowVectorXd& jz, double h,
                                    double min_omega = 0.0);

// Sets the servo targets so that the actuators hold the present (static)
// state; returns the residual of the force balance [N or N m].
double HoldWithActuators(const mjModel* m, mjData* d, const CraneModel& c);

struct GeometryCheck {
  double fk_max_error;      // |MuJoCo tip - eq. 1-4, 22-28 tip on `against`| [m], rigid and unloaded
  double pin_max_mismatch;  // largest gap in a linkage pin [m]
  int poses;
};

// n x n x n grid over the plant's three strokes: the simulated tip against the
// kinematics on the geometry `against` (the controller's nominal crane: how far
// its belief is from this plant; the plant's own: whether the MJCF is the
// crane the equations describe).
GeometryCheck CheckGeometry(const mjModel* m, mjData* d, const CraneModel& c, const kinematics::CraneGeometry& against,
                            int n);

}  // namespace crane::sim
