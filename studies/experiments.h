// The paper's experiments (sections 6 and 7, Figure 29) as named, runnable
// units: `lab-path`, `sim-path`, `impulse`, with overrides, their runs in
// parallel, CSVs and a summary beside the paper's figures.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "studies/lockstep.h"

namespace crane::studies {

using scenario::DefaultWeightsPath;
using scenario::ScenarioDir;

struct ExperimentOptions {
  std::string name;  // lab-path | sim-path | impulse; a scenario file's run name
  // "" : the named experiment; else this scenario file's run after its reference runs (the unloaded
  // one, and the uncompensated one when it has a compensator), measured as a batch row is
  // (studies/row_metrics.h) into the summary's `metrics` (ScenarioExperiment).
  std::string scenario_file;
  std::optional<kinematics::CylinderPositions> from, to;
  std::optional<double> payload_kg, duration_s;
  std::optional<double> transition;  // eq. 66's u~ (default ControllerConfig's)
  std::optional<bool> payload_adaptation;  // default on where the static compensator is
  // The flexible joint's stiffness over the scenario's (else the MJCF's): a plant eq. 54 does not describe.
  std::optional<double> flex_scale;
  // controller.frequency_identification for every run (default: the scenario's, off).
  std::optional<bool> frequency_identification;
  std::string model_path;    // "" : the shipped crane
  std::string weights_path;  // "" : DefaultWeightsPath()
  // On: the scenario file's run uses the estimator calibrated on its own crane
  // (studies/self_calibration.h; its files in out_dir/calibrations/), not weights_path.
  scenario::Calibration calibration;
  std::string out_dir;       // "" : no files
  int jobs = 0;              // runs in parallel; 0: one per core
};

const std::vector<std::string>& ExperimentNames();

// The options that run one scenario file (crane run FILE.yaml): its name, model and weights, the
// CSVs and summary into out_dir. Throws InputError naming the file, line and key.
ExperimentOptions ScenarioExperiment(const std::string& file, const std::string& out_dir);

// The runs an experiment consists of (with the options applied).
std::vector<RunSpec> ExperimentRuns(const ExperimentOptions& o);

struct ExperimentReport {
  nlohmann::ordered_json summary;
  std::vector<RunResult> runs;
  bool ok = true;         // every run settled (its verdict, metrics/verdict.h)
  bool completed = true;  // every run ran to its end (its CSV is written)
};

// Runs and measures; throws InputError for bad input.
// observers[i], if given, sees run i's every physics step.
using StepObserver = std::function<void(const mjModel*, const mjData*)>;
ExperimentReport RunExperiment(const ExperimentOptions& o, const std::vector<StepObserver>& observers = {});

}  // namespace crane::studies
