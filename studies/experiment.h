// The paper's experiments on the simulated crane, run with the controller in
// lockstep (controller at exactly 100 Hz of simulated time, physics at the
// model's step): one run is a path (or a rest) with a payload, a set of
// compensator blocks and an optional load impulse; its time series goes to a
// CSV written atomically.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"
#include "metrics/damping.h"
#include "metrics/deflection.h"
#include "metrics/verdict.h"
#include "scenario/run_spec.h"
#include "sim/model.h"

namespace crane::studies {

using scenario::Impulse;
using scenario::ModelOverrides;
using scenario::PathDuration;
using scenario::RunSpec;





struct RunResult {
  std::string name;
  double unloaded_tip_z = NAN;        // static tip z without payload at the path's end [m]
  std::string csv;                    // path written
  std::vector<double> time, tip_x, tip_z;  // 100 Hz [s, m]
  std::vector<double> u_comp;
  std::vector<double> omega_f;        // the bandpass centre [rad/s]
  int frequency_updates = 0;          // accepted periods of the frequency identification, at the end
  double simulated_s = 0.0;
  bool completed = true;              // ran to its end (no divergence, no fault)
  std::string failure;                // why not completed
  double window = metrics::VerdictCriteria{}.window;  // the spec's verdict.window: every final value's [s]
  metrics::RunVerdict verdict;        // settled, limit_cycle, ... (metrics/verdict.h); ok() = settled
};

// Runs one spec on its own copy of the model at `model_path`, writing the
// CSV to `csv_path` ("" to skip). Throws InputError for a bad model.
// `observer`, if given, sees the state after every physics step (recording
// for rendering; it must not change the state).
RunResult RunLockstep(const std::string& model_path, const RunSpec& spec,
                      const controller::DeflectionEstimator* estimator, const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {});
// What a study may do after each control step, with the step's output and the controller
// (studies/adaptation_loop.h opens the payload adaptation's loop with it).
using ControllerHook = std::function<void(double t, const controller::ControllerOutput&, controller::DeflectionController&)>;
// The same on a copy of an already compiled model (shared by a batch's workers).
RunResult RunLockstep(const mjModel* base, const RunSpec& spec, const controller::DeflectionEstimator* estimator,
                      const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {},
                      const ControllerHook& after_step = {});

// Mean of z over the last `window` [s] of a run [m].
double FinalValue(const std::vector<double>& t, const std::vector<double>& z, double window);

// The one set of static metrics (the paper's section 7), for experiments and batches alike.
// A run's final tip z: the mean over its last window (verdict.window, 5 s by default) [m].
inline constexpr double kSettleWindow = metrics::VerdictCriteria{}.window;  // the default window [s]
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

// The reference runs a run's metrics need: the same plant, path and gains with no payload, no
// compensator and no load impulse (the paper's "no payload" run), and with the payload and its
// impulses but no compensator.
RunSpec UnloadedReference(const RunSpec& run);
RunSpec UncompensatedReference(const RunSpec& run);
bool Compensated(const RunSpec& run);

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
