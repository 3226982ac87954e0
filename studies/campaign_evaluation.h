// The estimator trained on a realistic campaign against the one trained on
// the noise-free campaign: both with crane train's settings, both evaluated
// on held-out poses measured exactly (the truth) and on the laboratory path
// with ideal and with realistic transducers (crane calibrate --evaluate).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "studies/virtual_campaign.h"

namespace crane::studies {

// scenarios/realistic/lab-path.yaml: the realistic transducers and the lab path on them.
std::string RealisticSensorsFile();

// The spec a realistic campaign's estimator meets (issue 23): its held-out RMS
// within 15% of the noise-free one's, and the lab path's reduction (ideal
// transducers) within 0.5 points below it.
inline constexpr double kRealisticRmsMargin = 0.15;
inline constexpr double kRealisticLabPoints = 0.5;

struct EvaluationOptions {
  CampaignOptions ideal;      // the noise-free campaign (today's)
  CampaignOptions realistic;  // RealisticCampaign(...)
  int held_out_points = 200;  // placed at rest and read exactly
  int held_out_first = 1001;  // their first Halton index: apart from both campaigns' 1..400
  std::string model_path;     // the crane
  std::string out_dir;        // campaigns, held-out set, weights, evaluation.json
  int jobs = 0;
};

// Runs both campaigns and the held-out set, trains, evaluates; writes every
// file into out_dir and returns what evaluation.json has: per estimator the
// held-out RMS and max error [mm], crane train's own fit figures, the lab
// path's reduction [%] and compensated residual [mm] ideal and realistic; the
// wall time of each step [s]; a verdict, figure by figure; the spec above, met or not.
nlohmann::ordered_json EvaluateCampaigns(const EvaluationOptions& o,
                                         const std::function<void(const std::string&)>& progress = {});

}  // namespace crane::studies
