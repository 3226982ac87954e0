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
#include <vector>

#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"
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
  bool ok = true;
  std::string failure;                // why not ok (divergence, fault)
};

// Runs one spec on its own copy of the model at `model_path`, writing the
// CSV to `csv_path` ("" to skip). Throws sim::ModelError for a bad model.
// `observer`, if given, sees the state after every physics step (recording
// for rendering; it must not change the state).
RunResult RunLockstep(const std::string& model_path, const RunSpec& spec,
                      const controller::DeflectionEstimator* estimator, const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {});
// The same on a copy of an already compiled model (shared by a batch's workers).
RunResult RunLockstep(const mjModel* base, const RunSpec& spec, const controller::DeflectionEstimator* estimator,
                      const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer = {});

// Mean of z over the last `window` [s] of a run [m].
double FinalValue(const std::vector<double>& t, const std::vector<double>& z, double window);

// The one set of static metrics (the paper's section 7), for experiments and batches alike.
// A run's final tip z: the mean over the last 5 s [m].
inline constexpr double kSettleWindow = 5.0;  // [s]
double FinalTipZ(const RunResult& r);
// How much the tip still moves once settled: its range (max - min) over the
// same last 5 s [mm]. A mean hides a crane that hunts about its reference.
double FinalTipRangeMm(const RunResult& r);
// The static deflection [mm]: the unloaded run's final tip z minus this run's, on the same
// plant and path (positive: below the unloaded crane).
double StaticDeflectionMm(double z_run, double z_unloaded);
// The reduction [%] of a compensated run's static deflection against the uncompensated one's.
double ReductionPct(double deflection_mm, double uncompensated_mm);
// The reference runs a run's metrics need: the same plant, path and gains with no payload and no
// compensator (the paper's "no payload" run), and with the payload but no compensator.
RunSpec UnloadedReference(const RunSpec& run);
RunSpec UncompensatedReference(const RunSpec& run);
bool Compensated(const RunSpec& run);

struct DecayFit {
  double damping_ratio = 0.0;   // from the decay of the extrema of z - z_final
  double omega_d = 0.0;         // damped frequency [rad/s]
  double settling_time_s = 0.0; // from `from` until |z - z_final| stays within `band`
  int extrema = 0;              // how many extrema the fit used
};
// The oscillation of z after time `from` [s]: its successive extrema, until
// the first smaller than `floor` [m], are fitted with ln|A| = a - sigma t
// (least squares); zeta = sigma / sqrt(sigma^2 + omega_d^2), omega_d from
// the extrema's spacing; NaN with fewer than two extrema.
DecayFit FitDecay(const std::vector<double>& t, const std::vector<double>& z, double from, double z_final,
                  double band = 2e-3, double floor = 1e-3);
// The decay of a run's tip z after its (first) impulse, about the run's final tip z (FinalTipZ).
DecayFit ImpulseDecay(const RunResult& r, const RunSpec& spec);

}  // namespace crane::studies
