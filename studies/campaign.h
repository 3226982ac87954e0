// The virtual laser-tracker campaign (section 3.1): the simulated crane is
// brought to rest at each pose of a set covering the workspace, held by its
// hydraulics, once without and once with the payload; after settling the
// sensors and the tracker are read. Poses are simulated in parallel.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "controller/estimator/campaign.h"
#include "kinematics/kinematics.h"

namespace crane::studies {

struct CampaignOptions {
  int points = 400;                    // poses
  double payload_kg = 581.0;
  double settle_s = 2.0;               // simulated rest before reading [s]
  // The workspace box (sensor coordinates) [m]: around both paper paths.
  kinematics::CylinderPositions lo{0.32, 0.52, 1.9}, hi{0.58, 0.72, 4.4};
  int jobs = 0;                        // 0: one per core
};

// Low-discrepancy poses filling the box (Halton sequence, bases 2, 3, 5):
// deterministic, and every prefix covers the box evenly.
std::vector<kinematics::CylinderPositions> CampaignPoses(const CampaignOptions& o);

// Two rows per pose (0 kg, then the payload), in pose order whatever `jobs`.
// `progress(done, total)` is called from the workers (serialized).
std::vector<controller::Measurement> RunCampaign(const std::string& model_path, const CampaignOptions& o,
                                                 const std::function<void(int, int)>& progress = {});

}  // namespace crane::studies
