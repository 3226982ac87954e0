// One run of the crane as a scenario describes it: path, payload, load
// impulses, the controller's blocks and gains, the plant's overrides. Plain
// data, no MuJoCo: the deploy runtime reads scenarios too. The plant built
// from it is sim::PreparePlant; the schema and its defaults are
// scenario/scenario.h (docs/scenario.md).
#pragma once

#include <array>
#include <cstdint>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "controller/deflection_controller.h"
#include "kinematics/kinematics.h"

namespace crane::scenario {

// Plugin attributes to set before compiling: instance name -> attribute -> value
// (replacing the file's value, or added), typed: the one conversion to text is
// MuJoCo's plugin-config boundary (sim/model_source.h). The file is not changed.
// Two runs with equal overrides (and model file) are the same plant.
using PluginOverrides = std::map<std::string, std::map<std::string, double>>;

struct Impulse {
  double time = 20.0;      // start [s]
  double duration = 0.1;   // [s]
  double force = 4000.0;   // upward on the payload [N]: 400 N s
  bool operator==(const Impulse&) const = default;
};

// Changes to the compiled model for one run (a scenario's model_overrides).
struct ModelOverrides {
  std::optional<double> flex_stiffness;      // [N m/rad]
  std::optional<double> flex_damping;        // [N m s/rad]
  std::optional<double> telescope_friction;  // Coulomb friction of each stage (frictionloss) [N]
};

// A run's defaults live here, once: the members' initializers below are what
// a scenario file that leaves a key out gets (scenario.cc falls back to a
// default RunSpec), and what code that builds a RunSpec gets.
// Peak cylinder velocity over its full-command velocity that sets a path's
// duration when none is given (PathDuration).
inline constexpr double kDefaultSpeedFraction = 0.75;

// The crane's transducers as the plant reports them (sim::Sensors applies
// it; the controller sees only the result). Zero everywhere: ideal sensors.
struct SensorSpec {
  double position_noise = 0.0;             // standard deviation of each position reading [m]
  double position_resolution = 0.0;        // quantization step [m]; 0: none
  std::array<double, 3> position_bias{};   // x_m, x_k, x_t offsets [m]
  double pressure_noise = 0.0;             // standard deviation of each pressure reading [Pa]
  double pressure_resolution = 0.0;        // quantization step [Pa]; 0: none
  // Each transducer's own offset [Pa]: a-side and b-side of main, knuckle, telescope. Eq. 52
  // cancels an offset common to a and b by (1 - A_b/A_a); independent ones it does not.
  struct PressureBias {
    std::array<double, 3> a{}, b{};
    void SetAll(double v) { a.fill(v), b.fill(v); }
    bool operator==(const PressureBias& o) const { return a == o.a && b == o.b; }
  } pressure_bias;
  double delay = 0.0;                      // transport delay [s], in whole physics steps
  std::uint64_t seed = 1;                  // the noise's; the same seed, the same readings
  bool Ideal() const {
    return position_noise == 0 && position_resolution == 0 && position_bias == std::array<double, 3>{} &&
           pressure_noise == 0 && pressure_resolution == 0 && pressure_bias == PressureBias{} && delay == 0;
  }
};

// How a run is judged (metrics/verdict.h takes band and window as metrics::VerdictCriteria):
// keys verdict.band, verdict.window, verdict.motion_from; their defaults are here, once.
struct VerdictSpec {
  double band = 2e-3;   // half-width about the final mean [m]; also the settling time's band
  double window = 5.0;  // the last seconds judged, and the window of every final value [s]
  // The motion's metrics run from this time to the path's end [s]: the default leaves out the
  // static compensation's 2 s fade-in (the loaded crane lifted from rest) and 1 s after it.
  double motion_from = 3.0;
};

struct RunSpec {
  std::string name;
  ModelOverrides overrides;
  PluginOverrides plugin_overrides;  // hydraulic parameters, applied when the model is compiled
  double payload_kg = controller::kNominalPayloadKg;
  controller::ControllerConfig controller;
  kinematics::CylinderPositions from{}, to{};
  double path_start = 0.5;       // [s]
  double path_duration = 0.0;    // [s]; 0: from the cylinders' speeds (PathDuration)
  // Peak cylinder velocity over 1/k_ff: sets path_duration when none is given, and the
  // speed of the path from the measured pose (PathFromMeasured).
  double speed_fraction = kDefaultSpeedFraction;
  double duration = 30.0;        // simulated [s]
  SensorSpec sensors;
  // The load impulses, one list in time order and not overlapping (scenario.cc
  // checks it): what a plant built from this spec gets; the first is the one
  // the damping is measured after.
  std::vector<Impulse> impulses;
  VerdictSpec verdict;               // how the run is judged (verdict.band, verdict.window)
};

// Shortest path duration [s] with every cylinder's peak velocity within
// `fraction` of its full-command velocity (1/k_ff of Table 7).
double PathDuration(const kinematics::CylinderPositions& from, const kinematics::CylinderPositions& to,
                    double fraction = kDefaultSpeedFraction);

// The path a run drives, beginning where the crane is (`measured` [m], the first read) and
// ending at the spec's `to`, starting at path_start. Its duration is its own: the longer of
// path_duration (or PathDuration(from, to) when 0) and PathDuration(measured, to) at the
// spec's speed fraction, so a crane that is not exactly at `from` (a hold: from == to)
// moves at most at that speed, never as a step. Lockstep, deploy and replay all plan it here.
// Throws InputError naming path.speed_fraction if that duration exceeds 36000 s.
controller::Trajectory PathFromMeasured(const RunSpec& run, const controller::Vec3& measured);

// When a run is quiet: after its path and its last impulse [s]. Its verdict judges from here
// (metrics/verdict.h), in lockstep and on the bus alike.
double QuietFrom(const RunSpec& run);
// When the run's path ends [s].
double PathEnd(const RunSpec& run);

// share/crane/data/estimator_581kg.json beside the program (core/install_paths.h).
std::string DefaultWeightsPath();
// share/crane/scenarios/ beside the program: the paper's experiments as scenario files.
std::string ScenarioDir();

}  // namespace crane::scenario
