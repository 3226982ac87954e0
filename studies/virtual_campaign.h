// The virtual laser-tracker campaign (section 3.1): the simulated crane is
// brought to rest at each pose of a set covering the workspace, held by its
// hydraulics, once without and once with the payload; after settling the
// sensors and the tracker are read. Poses are simulated in parallel.
//
// By default (today's campaign, what data/campaign_581kg.csv is) the crane is
// placed at rest at each pose and read exactly. A realistic campaign (the
// options below, docs/controller.md "Virtual laser-tracker campaign") drives
// it there with the position controller as the laboratory did, reads its
// transducers with their noise and the tracker with its measurement noise,
// and averages each reading over a window.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "controller/estimator/campaign_file.h"
#include "core/random.h"
#include "kinematics/kinematics.h"
#include <mujoco/mujoco.h>
#include "scenario/run_spec.h"
#include "controller/paper_parameters.h"

namespace crane::studies {

// The laser tracker's measurement noise: Gaussian, independent in x and z,
// its standard deviation growing with the distance from the tracker to the
// reflector as a tracker's specification does: sigma = noise + noise_per_m * d.
struct TrackerSpec {
  double noise = 0.0;        // standard deviation at zero distance [m]
  double noise_per_m = 0.0;  // its growth per metre of distance [m/m]
  // Where the tracker stands (x, y across the crane's plane, z) [m]: on the
  // floor 4 m beside the crane's plane, 4.5-8.6 m from the reflector.
  std::array<double, 3> station{4.0, -4.0, 0.0};
  bool Ideal() const { return noise == 0.0 && noise_per_m == 0.0; }
};

// Leica Absolute Tracker AT960 class (the paper's instrument): the MPE of a
// 3D point is +-(15 um + 6 um/m) (ISO 10360-10; "typical results are half of
// the MPE"), taken here as two standard deviations (docs/model.md).
inline constexpr TrackerSpec kLaserTrackerClass{7.5e-6, 3.0e-6, {4.0, -4.0, 0.0}};

// The tracker's readings: the exact tip plus the noise of `spec`, from its own
// seeded stream (the same seed, the same readings, on every platform).
class VirtualTracker {
 public:
  VirtualTracker(const TrackerSpec& spec, std::uint64_t seed) : spec_(spec), normal_(seed) {}
  // The standard deviation at `tip` [m].
  double Sigma(const kinematics::TipPosition& tip) const;
  kinematics::TipPosition Measure(const kinematics::TipPosition& exact);

 private:
  TrackerSpec spec_;
  NormalStream normal_;
};

struct CampaignOptions {
  int points = 400;                    // poses
  int first = 1;                       // Halton index of the first pose (a held-out set takes another range)
  double payload_kg = controller::kNominalPayloadKg;
  double settle_s = 2.0;               // simulated rest before reading, placed at rest [s]
  // The workspace box (sensor coordinates) [m]: around both paper paths.
  kinematics::CylinderPositions lo{0.32, 0.52, 1.9}, hi{0.58, 0.72, 4.4};
  int jobs = 0;                        // 0: one per core

  // The realistic campaign; every default is today's (placed at rest, exact).
  // Drive each pose with the position controller (static and dynamic
  // compensation off) from the previous pose of the sequence (the first from
  // Halton index 0, the box's low corner), unloaded; hold it drive_settle_s
  // after the path's end, read over read_s; lift the payload over
  // load_ramp_s (minimum jerk: the winch taking it off the floor) while the
  // controller holds, hold drive_settle_s, read over read_s.
  bool drive = false;
  double drive_settle_s = 10.0;        // [s]
  double load_ramp_s = 2.0;            // [s]
  // The crane's transducers (the controller and the log read them; ideal by default).
  scenario::SensorSpec sensors;
  TrackerSpec tracker;                 // exact by default
  // Each reading the mean of the samples over this window, one per
  // controller period (10 ms); 0: a single reading, as today [s].
  double read_s = 0.0;
  // Seeds every pose's transducer and tracker noise by its Halton index,
  // so that a pose's readings are the same whatever `jobs`, `first` and
  // `points` (sensors.seed is not used).
  std::uint64_t seed = 1;

  bool Realistic() const { return drive || !sensors.Ideal() || !tracker.Ideal() || read_s > 0.0; }
};

// The realistic campaign the CLI's --realistic asks for: driven, the
// transducers `sensors` (scenarios/realistic/lab-path.yaml's), the AT960
// class tracker, 5 s windows (the loaded crane hunts about its reference by
// about a millimetre of tip at the first mode's period, ~0.8 s: 5 s average it out).
CampaignOptions RealisticCampaign(CampaignOptions base, const scenario::SensorSpec& sensors);

// Low-discrepancy poses filling the box (Halton sequence, bases 2, 3, 5, from
// index `first`): deterministic, and every prefix covers the box evenly.
std::vector<kinematics::CylinderPositions> CampaignPoses(const CampaignOptions& o);

// Two rows per pose (0 kg, then the payload), in pose order whatever `jobs`;
// `point` counts from 0 within the campaign. `progress(done, total)` is
// called from the workers (serialized). Throws std::runtime_error if a
// driven or read pose faults (the message names the pose).
std::vector<controller::Measurement> RunCampaign(const std::string& model_path, const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress = {});
// The same on a compiled plant (its plugin overrides compiled in) with a run's model overrides on
// each worker's copy: the crane a scenario describes (studies/self_calibration.h).
std::vector<controller::Measurement> RunCampaign(const mjModel* base, const scenario::ModelOverrides& overrides,
                                                 const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress = {});

}  // namespace crane::studies
