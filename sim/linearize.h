// The one linearization of the plant: one mj_step's Jacobians at the state in
// `d` (mjd_transitionFD, with the chamber pressures' columns at their own step)
// and the balanced eigensolve of any such system. `crane model-check`'s modes
// (sim::FirstVerticalMode) and `crane stability`'s period map
// (studies::LinearizePlant) are both built on it.
#pragma once

#include <Eigen/Dense>

#include "sim/model.h"

namespace crane::sim {

// x_{n+1} = a x_n + b u_n, y_n = c x_n + (D: not kept), state x = [dq (nv), qvel (nv), act (na)] as
// mjd_transitionFD orders it, u = ctrl (nu), y = sensordata.
struct StepJacobian {
  Eigen::MatrixXd a;  // [ns x ns]
  Eigen::MatrixXd b;  // [ns x nu]
  Eigen::MatrixXd c;  // [nsensordata x ns], the act columns through mj_forward (below)
};

// Central differences of one mj_step at d's state (d itself is left as it was). Each chamber
// pressure (~1e7 Pa) is stepped by kEpsPressure, everything else by kEpsMechanical (linearize.cc
// says why).
StepJacobian LinearizeStep(const mjModel* m, mjData* d, const CraneModel& crane);
inline constexpr double kEpsMechanical = 1e-6;
inline constexpr double kEpsPressure = 1.0;  // [Pa]

// Eigenvalues and, if asked, eigenvectors (in the original coordinates) of `a` balanced first:
// the state mixes Pa (1e7) with rad, and unbalanced, the QR algorithm's rounding moves the
// lightly damped modes by several percent of their damping.
struct EigenSystem {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;  // empty unless asked
};
EigenSystem BalancedEigen(const Eigen::MatrixXd& a, bool vectors);

}  // namespace crane::sim
