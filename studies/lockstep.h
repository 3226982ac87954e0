// The lockstep runner: one run of a spec on the simulated crane with the controller in lockstep
// (controller at exactly 100 Hz of simulated time, physics at the model's step): a path (or a rest)
// with a payload, a set of compensator blocks and its load impulses; its time series goes to a CSV
// written atomically. The reference runs a run's metrics compare against (studies/run_metrics.h).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"
#include "metrics/verdict.h"
#include "scenario/run_spec.h"
#include "sim/model.h"

namespace crane::studies {

using scenario::Impulse;
using scenario::ModelOverrides;
using scenario::PathDuration;
using scenario::RunSpec;

// The trace's columns, one row per controller step, units in the names: the CSV's header and, in
// this order, RunResult::columns. The CSV prints each with `digits` significant digits (%.Ng),
// or `digits` decimals when `fixed` (%.Nf: the time).
struct TraceColumn {
  const char* name;
  int digits;
  bool fixed = false;
};
const std::vector<TraceColumn>& TraceColumns();

struct RunResult {
  std::string name;
  double unloaded_tip_z = NAN;        // static tip z without payload at the path's end [m]
  std::string csv;                    // path written
  std::vector<double> time, tip_x, tip_z;  // 100 Hz [s, m]
  std::vector<double> u_comp;
  std::vector<double> omega_f;        // the bandpass centre [rad/s]
  // Every column of the CSV (TraceColumns()'s order), unrounded: the CSV prints these numbers. The
  // vectors above are the ones the metrics read, kept apart so that no caller indexes columns.
  std::vector<std::vector<double>> columns;
  int frequency_updates = 0;          // accepted periods of the frequency identification, at the end
  double stiffness_scale = 1.0;       // the stiffness adaptation's scale of the static compensation, at the end
  double stiffness_ratio = NAN;       // the first mode over eq. 54 it identified in its window (NaN: none)
  double simulated_s = 0.0;
  bool completed = true;              // ran to its end (no divergence, no fault)
  std::string failure;                // why not completed
  double window = scenario::VerdictSpec{}.window;  // the spec's verdict.window: every final value's [s]
  metrics::RunVerdict verdict;        // settled, limit_cycle, ... (metrics/verdict.h); ok() = settled
};

// The trace's column `name` (TraceColumns()) of a run, unrounded; std::out_of_range for a name the
// trace has not.
const std::vector<double>& Column(const RunResult& r, std::string_view name);

// Runs one spec on its own copy of the model at `model_path`, writing the
// CSV to `csv_path` ("" to skip). Throws InputError for a bad model.
// `observer`, if given, sees the state after every physics step (recording
// for rendering; it must not change the state).
RunResult RunLockstep(const std::string& model_path, const RunSpec& spec,
                      const controller::DeflectionEstimator* estimator, const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {});
// What a study may do after each control step, with the step's output and the controller
// (studies/adaptation_loop.h opens the payload adaptation's loop with it).
using ControllerHook =
    std::function<void(double t, const controller::ControllerOutput&, controller::DeflectionController&)>;
// The same on a copy of an already compiled model (shared by a batch's workers).
RunResult RunLockstep(const mjModel* base, const RunSpec& spec, const controller::DeflectionEstimator* estimator,
                      const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {},
                      const ControllerHook& after_step = {});

// The reference runs a run's metrics need: the same plant, path and gains with no payload, no
// compensator and no load impulse (named "unloaded"), and with the payload and its impulses but no
// compensator ("uncompensated"); "-paper" added for a run of the paper's configuration.
RunSpec UnloadedReference(const RunSpec& run);
RunSpec UncompensatedReference(const RunSpec& run);
bool Compensated(const RunSpec& run);

// A comparison's runs are named for what they are, the names the palette shows (renders/palette.h):
// "unloaded" (no payload), "compensated" (a compensator on), else "uncompensated"; with "-paper"
// when `name` is a run of the paper's configuration (ends in "-paper").
std::string RunPartName(const RunSpec& run);

}  // namespace crane::studies
