// Stability of the dynamic compensator (issue 13 part 8, the paper's future
// work): the largest k_pL that keeps the loop of section 4 stable, from a
// linearization of the plant (mjd_transitionFD) closed with the controller's
// dynamic path as a discrete linear system at 100 Hz, checked against the
// nonlinear lockstep on each side of the margin. docs/controller.md,
// "Stability of the dynamic compensator", has the reasoning and the table.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "kinematics/kinematics.h"
#include "studies/run_metrics.h"
#include "controller/io/control_period.h"
#include "controller/paper_parameters.h"

namespace crane::studies {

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

struct Margin {
  double k_pl = NAN;              // the largest k_pL with every non-drift eigenvalue inside the unit circle [1/bar]
  double crossing_omega = NAN;    // |s| of the eigenvalue that leaves the circle there [rad/s]
  double crossing_frequency = NAN;  // its damped frequency, Im s [rad/s]
  double rho_open = NAN;          // spectral radius at k_pL = 0
  int drift_modes = 0;            // at k_pL = 0
  int drift_modes_at_margin = 0;  // the same count at the margin (a loop mode slowed into the cluster if not)
};
// Scans k_pL upwards from `k_start` by factors of 1.25 up to `k_cap` [1/bar]
// for the first k with radius >= 1, then bisects to a relative `tolerance`.
// NaN k_pl if stable up to the cap.
Margin FindMargin(const LinearPlant& p, const LinearCompensator& c, double k_start = 1e-3, double k_cap = 100.0,
                  double tolerance = 1e-5);

// The oscillation of a nonlinear run after the impulse, from the load
// pressure p_L (eq. 52, where the loop closes) at every physics step: in
// windows of 1 s, each detrended (the boom drifts: nothing regulates its
// position with position control off), the peak-to-peak amplitude A_i; a
// least-squares fit ln A_i = a + sigma t; the frequency from the detrended
// signal's zero crossings in the last windows.
struct EnvelopeFit {
  double growth_rate = NAN;     // sigma over the whole run after the impulse [1/s]
  double omega = NAN;           // of the oscillation in the last 5 s [rad/s]
  double first_bar = NAN;       // A of the first window [bar]
  double last_bar = NAN;        // A of the last window [bar]
  int windows = 0;              // in the fit (A above 0.01 bar)
  bool saturated = false;       // u_comp reached its limit after the impulse
  // "decays": the last window's A below a tenth of the first's; "grows": above
  // the first's; "persists": between (a limit cycle, or a decay slower than
  // e^-2.3 over the run); "-": no oscillation above 0.01 bar.
  std::string verdict;
};
EnvelopeFit FitEnvelope(const std::vector<double>& t, const std::vector<double>& p_load_bar, double from,
                        bool saturated);

struct StabilityOptions {
  double xt_from = 2.0, xt_to = 4.6, xt_step = 0.4;  // [m]
  double x_m = 0.395, x_k = 0.6151;  // Figure 15's pose, the impulse experiment's [m]
  double payload_kg = controller::kNominalPayloadKg;
  double below = 0.8, above = 1.25;  // the time-domain runs' k_pL over the margin
  // The margin runs' load impulse: 40 N s, a tenth of Figure 29's, so that
  // u_comp stays below its clamp of 0.5 at the margin's gains for the first
  // cycles (the shipped-gain run has Figure 29's 4000 N for 0.1 s).
  double check_force = 400.0;        // [N], for 0.1 s
  // The margin runs on the valve the linearization has (the main valve's
  // overlap removed, eq. 66 off): what the linear analysis predicts, to tell
  // the valve's part in a disagreement from the rest of the nonlinearities.
  bool linear_valve = false;
  bool time_domain = true;
  double duration_s = 30.0;          // each nonlinear run [s]
  std::string model_path;            // "" : the shipped crane
  int jobs = 0;                      // nonlinear runs in parallel
};

struct StabilityRow {
  double x_t = 0.0;                  // [m]
  double omega_f = 0.0;              // eq. 54 [rad/s]
  double p_load_bar = 0.0;           // static load pressure [bar]
  Margin margin;
  double shipped_k_pl = 0.0;         // ControllerConfig's default [1/bar]
  double rho_shipped = NAN;          // the spectral radius there
  double drift_growth_shipped = NAN; // the drift modes' largest Re s there [1/s]
  ModeEstimate open_mode, shipped_mode;  // first vertical mode at k_pL = 0 and at the shipped k_pL
  // Every oscillatory closed-loop pair from 0.5 to 25 rad/s at the shipped k_pL, slowest first: the
  // feedback adds a slower pair (about 3.8 rad/s at 3.3 m) that the continuation above does not
  // follow and that dominates the tip's response to an impulse (docs/controller.md).
  std::vector<ModeEstimate> shipped_modes;
  // Nonlinear lockstep impulse runs (position control off, dynamic on):
  // Figure 29's at the shipped k_pL (its damping ratio as `crane experiment
  // impulse` measures it, FitDecay of tip z), and the margin's two sides.
  EnvelopeFit shipped_run, below_run, above_run;
  double shipped_damping_nonlinear = NAN;
  bool ran_time_domain = false;
};

struct StabilityReport {
  std::vector<StabilityRow> rows;
  double wall_s = 0.0;
  double simulated_s = 0.0;
  std::string model;
};

// The x_t grid of the options (from, from + step, ..., up to `to` within
// 1e-9); throws InputError naming the option for an empty, reversed or
// out-of-stroke grid.
std::vector<double> StabilityGrid(const StabilityOptions& o);

StabilityReport RunStability(const StabilityOptions& o);

}  // namespace crane::studies
