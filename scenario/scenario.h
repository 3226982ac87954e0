// Scenario files: one run of the simulated crane described in YAML (path,
// payload, load impulses, compensator blocks, gains, model overrides,
// duration, estimator weights), read strictly: an unknown key, a wrong type,
// a value outside its physical range or a missing required field is an
// error naming the file, the line and the key path. Schema: docs/scenario.md.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "scenario/run_spec.h"

namespace YAML {
class Node;
}

namespace crane::scenario {

// Line number for messages: yaml-cpp's 0-based mark, 1-based, and 1 for a
// node that has none (an empty file).
int LineOf(const YAML::Node& n);

// The longest a scenario's durations may be, given or derived [s].
inline constexpr double kMaxDuration = 36000.0;

// The deployment's own safety bounds (crane deploy; the lockstep run uses them too).
struct DeploySafety {
  // The largest values a scenario may set (docs/can.md, "Start pose"): beyond them it is refused
  // (exit 2 naming the key), so neither check can be turned off. 50 mm is as far as the path
  // from the measured pose may be from the one the scenario names; 100 mm and 100 cycles (1 s) let
  // a runaway cylinder go at most 1 s (about 30 mm main, 300 mm telescope at full flow) past 100 mm.
  static constexpr double kMaxStartTolerance = 0.05;     // [m]
  static constexpr double kMaxTrackingErrorLimit = 0.1;  // [m]
  static constexpr int kMaxTrackingErrorCycles = 100;    // [cycles of 10 ms]
  // The path starts at the measured pose; farther than this from `path.from`
  // on any cylinder, deploy refuses to start (exit 2) [m].
  double start_tolerance = 0.01;
  // Tracking-error watchdog: |modified reference - measured| above the limit
  // on any cylinder for `tracking_error_cycles` cycles in a row is a fault.
  double tracking_error_limit = 0.05;  // [m]
  int tracking_error_cycles = 50;      // [cycles of 10 ms]
  // The plausible reading of each position sensor [m] (main, knuckle in sensor coordinates, the
  // telescope's x_t): the crane's strokes with a margin. A reading outside is a fault of the CAN
  // layer (backends/can/can_crane.h), which takes these and no numbers of its own. The defaults are
  // the laboratory crane's end stops (controller/kinematics/nominal.h) with 20 mm (x_t: 20, 25 mm).
  static constexpr double kMaxPosition = 20.0;  // [m]: a bound on a typo, not on a crane
  std::array<double, 3> position_min{0.04, 0.07, 0.98};
  std::array<double, 3> position_max{0.78, 0.82, 8.96};
};

// The estimator calibrated on the scenario's own crane (issue 23 part 3; studies/self_calibration.h):
// before the run, the virtual laboratory campaign on this plant (its overrides, its transducers),
// then crane train's fit; the estimator replaces `weights`. Off by default (campaign "none").
struct Calibration {
  static constexpr int kMaxPoints = 2000;
  std::string campaign = "none";  // none | realistic (driven, noisy, the tracker) | noise-free (placed, exact)
  int points = 400;               // poses (Halton indices 1..points)
  double settle_s = 10.0;         // realistic: the hold before each reading; noise-free: the rest [s]
  double read_s = 5.0;            // realistic: each reading's averaging window [s]
  bool On() const { return campaign != "none"; }
};

struct Scenario {
  RunSpec run;               // everything the lockstep run needs
  DeploySafety deploy;
  Calibration calibration;   // the estimator from the crane itself (off: from `weights`)
  std::string model_path;    // resolved ("" : the shipped crane)
  std::string weights_path;  // resolved ("" : data/estimator_581kg.json)
  // The estimator weights this scenario's controller uses (weights_path or the project's).
  std::string Weights() const;
};

// The estimator a scenario's static compensator needs: from `weights` when
// given (a --weights option), else from the scenario's; empty when static
// compensation is off. Throws InputError naming the file.
std::optional<controller::DeflectionEstimator> EstimatorFor(const Scenario& s, const std::string& weights = "");

// Reads and validates `path`; relative model and weights paths are relative to it.
Scenario LoadScenario(const std::string& path);
// The same from a YAML node (sweeps build theirs); `where` names the file for messages.
Scenario ParseScenario(const YAML::Node& node, const std::string& where, const std::string& base_dir);

// The fully resolved scenario, every key with its value, as YAML that
// LoadScenario reads back to the same run.
std::string ScenarioYaml(const Scenario& s);

}  // namespace crane::scenario
