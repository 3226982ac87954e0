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
#include "studies/linear_loop.h"
#include "studies/run_metrics.h"
#include "controller/io/control_period.h"
#include "controller/paper_parameters.h"

namespace crane::studies {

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
