// The payload adaptation's loop (docs/controller.md, "Payload adaptation"), analysed where it
// closes: at rest. The scale s multiplies the static compensation; the position loops take the
// crane to the references it modifies; the load pressure there (eq. 52), notched at the first
// mode and low-passed, gives the payload estimate and its target T = m_hat / m_model. While the
// reference rests and the bandpass is quiet, s moves toward T by at most payload_rate per second:
// for |T - s| below one step that is s_{k+1} = T_k, a loop whose gain is T's response to s.
//
// Opening the loop (DeflectionController::HoldPayloadScale) and stepping s by ds gives that
// response, h(t) = (T_stepped(t) - T_held(t)) / ds, on the transducers without noise and
// quantization (the loop's own dynamics; their offsets and delay stay). Its total variation, sum |h_k - h_{k-1}|, is
// the l1 norm of the loop's impulse response: it bounds the loop's gain at every frequency and the incremental gain of
// the rate-limited loop, so below 1 the loop is stable whatever its phase (small-gain theorem; Desoer & Vidyasagar,
// Feedback Systems, 1975, ch. III). Its final value is the quasi-static gain dT/ds; the adaptation ends at the fixed
// point s* = T(s*), which the time-domain check (the loop closed from a wrong scale) must reach.
#pragma once

#include <string>
#include <vector>

#include "metrics/verdict.h"
#include "studies/lockstep.h"

namespace crane::studies {

// The describing function of the open loop (Slotine & Li, Applied Nonlinear Control, 1991, ch. 5):
// the scale driven as s0 + a sin(w t), the target's first harmonic at w over a, N(a, w). The
// rate limit bounds what the closed loop can do: a w <= payload_rate, so a runs up to that. A
// small-signal bound below 1 does not rule out a limit cycle at an amplitude where the valves'
// deadbands and eq. 66's transition change the gain; |N| >= 1 somewhere does not rule it out.
struct DescribingPoint {
  double omega = 0.0;      // [rad/s]
  double amplitude = 0.0;  // of the scale [-]
  double gain = 0.0;       // |N| [-]
  double phase_deg = 0.0;  // arg N [deg]
};

struct AdaptationLoopOptions {
  double settle_s = 20.0;     // the closed loop at rest before it is opened [s]
  double step = 0.05;         // the scale's step [-]
  double record_s = 20.0;     // the open loop's response after the step [s]
  double start_scale = 0.5;   // the time-domain check's wrong scale, held for the first 5 s [-]
  double check_s = 40.0;      // the check's length [s]
  // The describing function's grid: frequencies as multiples of eq. 54's at the pose, amplitudes
  // as shares of the largest the rate limit allows there (payload_rate / w). Empty: not computed.
  std::vector<double> df_frequencies{0.1, 0.25, 0.5, 0.75, 0.9, 1.0, 1.1, 1.25};
  std::vector<double> df_amplitudes{0.1, 0.3, 1.0};
  double df_cycles = 40.0;    // periods driven (at most 60 s of them); the first quarter discarded [-]
};

struct AdaptationLoopReport {
  kinematics::CylinderPositions pose{};  // where the crane rests (the scenario's path end) [m]
  double payload_kg = 0.0;               // the plant's
  double settled_scale = 0.0;            // s when the loop was opened [-]
  double settled_target = 0.0;           // the target's mean over the second before the step [-]
  double dc_gain = 0.0;                  // h's mean over the last 2 s [-]
  double l1_gain = 0.0;                  // h's total variation, the initial jump included [-]
  double peak_gain = 0.0;                // max |h| [-]
  bool small_gain = false;               // l1_gain < 1
  std::vector<double> t, h;              // the step response, t from the step [s]
  // The check: s held at start_scale for 5 s, then the loop closed.
  double check_final_scale = 0.0, check_final_target = 0.0;
  double converged_s = 0.0;              // after release, when |s - final| last exceeded 1e-3 [s]
  metrics::RunVerdict check_verdict;     // the tip's, over the check's last window
  std::string failure;                   // "" unless an open-loop run failed (then its figures mean nothing)
  std::vector<DescribingPoint> describing;  // the grid, frequency-major
  DescribingPoint describing_max;           // the largest |N|
};

// The loop of `spec`'s crane, controller and sensors, at rest at its path's end. Throws
// std::invalid_argument when the spec's controller does not adapt (static compensation and payload
// adaptation on, an estimator with a payload model), InputError for a bad model.
AdaptationLoopReport AnalyseAdaptationLoop(const mjModel* model, const RunSpec& spec,
                                           const controller::DeflectionEstimator& estimator,
                                           const AdaptationLoopOptions& options = {});

// The total variation of a sampled response starting from 0: |h_0| + sum |h_k - h_{k-1}|.
double TotalVariation(const std::vector<double>& h);

}  // namespace crane::studies
