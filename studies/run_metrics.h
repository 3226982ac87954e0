// The one set of metrics of lockstep runs (studies/lockstep.h), for the experiments and batches
// alike: a run's final tip z and its range, its verdict, the static deflection and the reduction
// against the reference runs, the tip during the motion against the unloaded run's, the decay after
// an impulse. The deflection's sign and the final value are metrics/deflection.h's.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "metrics/damping.h"
#include "metrics/deflection.h"
#include "metrics/verdict.h"
#include "scenario/run_spec.h"
#include "studies/lockstep.h"

namespace crane::studies {

// The one set of static metrics (the paper's section 7), for experiments and batches alike.
// A run's final tip z: the mean over its last window (verdict.window, 5 s by default) [m].
inline constexpr double kSettleWindow = scenario::VerdictSpec{}.window;  // the default window [s]
double FinalTipZ(const RunResult& r);
// How much the tip still moves at the end: its range (max - min) over the
// same window [mm]. A mean hides a crane that hunts about its reference.
double FinalTipRangeMm(const RunResult& r);
using scenario::QuietFrom;
// The verdict of a run that completed, from its tip x and z (metrics::Judge with the spec's criteria).
metrics::RunVerdict JudgeRun(const RunResult& r, const RunSpec& spec);
// The static deflection [mm] (metrics/deflection.h: the lockstep runs' metric, not model-check's
// equilibrium deflection): the unloaded run's final tip z minus this run's, on the same plant and
// path, with the one sign (positive: below the unloaded crane).
double StaticDeflectionMm(double z_run, double z_unloaded);
// The reduction [%] of a compensated run's static deflection against the uncompensated one's.
double ReductionPct(double deflection_mm, double uncompensated_mm);
// A run as the static metrics see it: what it is called in a null's reason ("the unloaded reference
// run"), its final tip z, its verdict.
struct Judged {
  std::string role;
  double final_z = NAN;  // [m]
  metrics::RunVerdict verdict;
};
// The static deflection (against the unloaded run) and, given the uncompensated run, the reduction;
// each null, with the reason, unless every run it rests on settled, and the reduction also when the
// uncompensated deflection is within the verdict band (`band` [m]). For experiments and batches alike.
struct StaticComparison {
  double deflection_mm = NAN, reduction_pct = NAN;
  std::string deflection_null, reduction_null;  // "" when a number
};
StaticComparison CompareStatic(const Judged& run, const Judged& unloaded, const Judged* uncompensated, double band);

// The tip during the motion against the unloaded reference run at the same time (the paper's
// Figures 23, 26, 27: "the crane tip ... follow[s] the same position as in the no-load case"):
// over the window [verdict.motion_from, the path's end], the largest |z - z_unloaded| and
// |x - x_unloaded| and their RMS [mm], on the 100 Hz grid both runs share. Null, with the reason,
// when a run did not reach the window's end or the window is empty. For experiments and batches.
struct TipTrace {
  const std::vector<double>* time = nullptr;  // [s]
  const std::vector<double>* tip_x = nullptr;  // [m]
  const std::vector<double>* tip_z = nullptr;  // [m]
  std::string role;  // "this run", "the unloaded reference run": for a null's reason
};
struct MotionDeviation {
  double from = NAN, to = NAN;              // the window [s]
  double max_z_mm = NAN, rms_z_mm = NAN;    // |z - z_unloaded|
  double max_x_mm = NAN, rms_x_mm = NAN;    // |x - x_unloaded|
  double max_z_at_s = NAN;                  // when |z - z_unloaded| is largest [s]
  double signed_max_z_mm = NAN;             // z - z_unloaded there (positive: above the unloaded tip)
  std::string null;                         // why not measured ("" when measured)
};
MotionDeviation CompareMotion(const TipTrace& run, const TipTrace& unloaded, double from, double to);
// The window of a run's motion metrics: [verdict.motion_from, PathEnd].
std::pair<double, double> MotionWindow(const RunSpec& run);
TipTrace Trace(const RunResult& r, std::string role);


struct DecayFit {
  double damping_ratio = NAN;    // fitted over the whole decay (metrics/damping.h); NaN: see damping_reason
  double omega_d = NAN;          // the damped frequency the fit found [rad/s]
  double settling_time_s = NAN;  // from `from` until |z - z_final| stays within the band; NaN: never
  std::string damping_reason, settling_reason;  // why NaN ("" when a number)
  // What the data determine of zeta: damping_ratio, or max_zeta when the decay is aperiodic (it has no
  // oscillation to time, metrics/damping.h); NaN otherwise.
  double zeta_lower_bound = NAN;
  // A second mode beside the dominant one, when the fit finds one (metrics/damping.h); NaN if not.
  double second_damping_ratio = NAN, second_omega_d = NAN;
};
// The oscillation of z over [from, to): one or two damped modes with offset and drift
// fitted to every sample (metrics::FitDampedMode), and the settling time into
// `band` about z_final (null when z still leaves the band in the last `window`).
DecayFit FitDecay(const std::vector<double>& t, const std::vector<double>& z, double from, double to, double z_final,
                  double band, double window);
// The decay of a run's tip z after its first impulse (until the next one, or the end), about
// the run's final tip z, with the spec's verdict band and window; all NaN without an impulse.
DecayFit ImpulseDecay(const RunResult& r, const RunSpec& spec);

}  // namespace crane::studies
