// Each crane calibrated on itself (issue 23 part 3): the laboratory's procedure (section 3.1) run on
// the plant a scenario describes — its compiled plugin overrides, its model overrides, its own
// transducers with their offsets — then crane train's fit (controller::TrainOnCampaign). The
// estimator is what a laboratory calibrating that crane would get; a batch case or a `crane run`
// with `calibration.campaign` set uses it in place of the weights file.
#pragma once

#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "controller/estimator/campaign_file.h"
#include "scenario/scenario.h"
#include "studies/virtual_campaign.h"

namespace crane::studies {

// The campaign `c` asks for on a run's crane: the realistic one (driven, the run's transducers, the
// AT960-class tracker, every pose's noise seeded from the run's sensors.seed) or the noise-free one
// (placed at rest, read exactly), at the calibration payload (581 kg, the laboratory's).
CampaignOptions CampaignFor(const scenario::Calibration& c, const scenario::RunSpec& run, int jobs);

struct SelfCalibration {
  std::vector<controller::Measurement> rows;  // the campaign, two rows per pose
  controller::DeflectionEstimator estimator;
  double campaign_s = 0.0, training_s = 0.0;  // wall time [s]
};

// Runs the campaign on `plant` (compiled with run.plugin_overrides) with run.overrides on each copy,
// and trains; `source` names the campaign in the estimator's info and in errors. Throws
// std::runtime_error when a pose faults.
SelfCalibration CalibrateOnItself(const mjModel* plant, const scenario::RunSpec& run, const scenario::Calibration& c,
                                  const std::string& source, int jobs);

// What identifies a self-calibration: the plant and the campaign (the crane's file, its overrides,
// its transducers, the calibration block), not the run's path, payload or controller. Cases with
// equal keys share one calibration.
std::string CalibrationKey(const scenario::Scenario& sc);

// A crane's calibration as a batch keeps it: the estimator, and what the case's row says of it.
struct Calibrated {
  controller::DeflectionEstimator estimator;
  // id (crane-HASH, the key's), campaign, points, campaign_csv, weights, campaign_s, training_s,
  // fit_held_out_rms_mm, fit_held_out_max_mm, training_rms_mm, resumed.
  nlohmann::ordered_json row;
};
// Calibrates sc's crane (`m` compiled with its plugin overrides; `key` = CalibrationKey(sc)) into
// folder/crane-HASH/: key.yaml, campaign.csv, then estimator.json (last: marks it complete). A
// folder that holds the same key's complete calibration is read back, not rerun. folder "": no files. `jobs`: the
// campaign's poses and the training's members in parallel (the result does not depend on it; a batch passes 1, its
// cases being parallel already).
Calibrated CalibrateInto(const mjModel* m, const scenario::Scenario& sc, const std::string& key,
                         const std::string& folder, int jobs);

}  // namespace crane::studies
