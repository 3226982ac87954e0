// The dynamic compensator's loop as a linear system (the margin search's model, studies/stability.h):
// the plant linearized at rest at one pose over one control period, the controller's dynamic path
// per unit k_pL as a discrete system, the closed loop, its eigenvalues on the balanced matrix, its
// spectral radius without the drift modes, and the vertical mode followed in k_pL.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <string>

#include "controller/io/control_period.h"
#include "controller/paper_parameters.h"
#include "kinematics/kinematics.h"

namespace crane::studies {

// The continuous s of a discrete eigenvalue z over the sample time ts: ln z / ts [1/s].
std::complex<double> ToS(std::complex<double> z, double ts);

// The plant at rest at one pose, linearized over one control period (zero-
// order hold of the main valve's command), state x = [dq (nv), qvel (nv),
// act (na)] as mjd_transitionFD orders it, at the 100 Hz grid:
//   x_{k+1} = phi x_k + gamma u_k,   p_L,k = c_pl x_k [bar],   tip z_k = c_tip x_k [m].
// The valve command u is the main valve's opening: the main valve's overlap is
// removed and eq. 66 taken as the identity (docs/controller.md).
struct LinearPlant {
  kinematics::CylinderPositions pose{};
  double sample_time = controller::kControlPeriod;  // [s]
  int steps = 10;                // physics steps per period
  int nv = 0, na = 0;
  Eigen::MatrixXd phi;           // [ns x ns]
  Eigen::VectorXd gamma;         // [ns], per unit of main valve command
  Eigen::RowVectorXd c_pl;       // load pressure, eq. 52 [bar per state unit]
  Eigen::RowVectorXd c_tip;      // tip z [m per state unit]
  Eigen::MatrixXd mass;          // joint-space inertia at the pose [nv x nv]
  // The per-step Jacobians the period map is composed from.
  Eigen::MatrixXd a_step;
  Eigen::VectorXd b_step;
  double p_load_bar = 0.0;       // the static load pressure at the pose [bar]
};

// Brings the crane (payload `payload_kg`) to rest at `pose` as lockstep does
// (sim::PreparePlant, then `settle_s` [s] with the valves shut), on a copy of
// the model at `model_path` with the main valve's overlap removed, and
// linearizes it. Throws InputError for a bad model or pose.
LinearPlant LinearizePlant(const std::string& model_path, const kinematics::CylinderPositions& pose,
                           double payload_kg, double sample_time = controller::kControlPeriod,
                           double settle_s = 2.0);

// The controller's dynamic path (eq. 52, 59-62, 57 with the damping sign) as
// a discrete system per unit k_pL, state z = [x_prev, y_hp, y_lp] [bar]:
//   z_{k+1} = a z_k + b p_k,   u_k = k_pL (c z_k + d p_k)
// (the bandpass's output uses the updated state: a direct feedthrough d).
struct LinearCompensator {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  Eigen::RowVector3d c;  // per unit k_pL [1/bar * bar]
  double d = 0.0;
  double omega_f = 0.0;  // the bandpass centre, eq. 54 at the pose's x_t [rad/s]
};
LinearCompensator LinearizeCompensator(double omega_f, double sample_time);

// The closed loop [x; z] at k_pL [1/bar].
Eigen::MatrixXd ClosedLoop(const LinearPlant& p, const LinearCompensator& c, double k_pl);
// Its eigenvalues, computed on the balanced matrix (the state mixes Pa with rad).
Eigen::VectorXcd ClosedLoopEigenvalues(const LinearPlant& p, const LinearCompensator& c, double k_pl);

// Closed-loop eigenvalues slower than this, |s| = |ln z| / T [1/s] (time
// constants beyond 10 s), are the positions nothing regulates with position
// control off: at k_pL = 0 the oil locked in each of the six chambers, each
// a conserved quantity at rest (z = 1 within the finite differences' 0.005
// 1/s). They are left out of the spectral radius and counted; their fastest
// growth is reported (a creep of the boom over minutes, which the position
// loops hold in every run but Figure 29's).
inline constexpr double kDriftRate = 0.1;  // [1/s]

struct SpectralRadius {
  double rho = 0.0;                 // the largest |z| of the other eigenvalues
  std::complex<double> dominant;    // the eigenvalue that has it
  int drift_modes = 0;              // eigenvalues left out (slower than kDriftRate)
  double drift_growth = -INFINITY;  // the largest Re s among them [1/s]
};
SpectralRadius ClosedLoopRadius(const LinearPlant& p, const LinearCompensator& c, double k_pl);

struct ModeEstimate {
  double omega = NAN;          // undamped natural frequency [rad/s]
  double damping_ratio = NAN;  // [-]
  std::complex<double> z;      // the eigenvalue at 100 Hz
};
// The open loop's first vertical mode (of the oscillatory eigenvalues below
// 100 rad/s, the one that moves the tip vertically the most per unit of
// kinetic energy, as sim::FirstVerticalMode), followed by continuation in
// k_pL from 0 to k_pl.
ModeEstimate ClosedLoopVerticalMode(const LinearPlant& p, const LinearCompensator& c, double k_pl);

}  // namespace crane::studies
