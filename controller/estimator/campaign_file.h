// The laser-tracker campaign's file (section 3.1): one row per measurement,
// the cylinder positions the crane's sensors read and the tip the tracker
// saw, with and without the payload. The simulated campaign (crane
// calibrate) and a real one write the same format; crane train reads it.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "controller/estimator/training.h"
#include "core/errors.h"

namespace crane::controller {

struct Measurement {
  int point = 0;            // pose number; each pose is measured without and with the payload
  double payload_kg = 0.0;
  double x_m = 0.0, x_k = 0.0, x_t = 0.0;  // sensors [m]
  double tip_x = 0.0, tip_z = 0.0;         // tracker [m]
  double p_a_main = 0.0, p_b_main = 0.0;   // main cylinder's chamber pressures [Pa]
};

// "point,payload_kg,x_m_m,x_k_m,x_t_m,tip_x_m,tip_z_m,p_a_main_pa,p_b_main_pa"
extern const char* const kCampaignHeader;

// A bad campaign file: InputError naming the file, the line and the column.
std::vector<Measurement> ReadCampaign(const std::string& path);
// Atomic: written to path.tmp, renamed when complete.
void WriteCampaign(const std::string& path, const std::vector<Measurement>& rows);

// Pairs each pose's unloaded and loaded rows into a training sample:
// delta = tip(loaded) - tip(unloaded) at the mean of the two rows'
// positions, and both load pressures (eq. 52 with `area_ratio`). Every pose
// needs exactly one unloaded row and one with `payload_kg`.
std::vector<Sample> DeflectionSamples(const std::vector<Measurement>& rows, double payload_kg,
                                      const std::string& where, double area_ratio = kMainAreaRatio);

// Every k-th sample (k >= 2) held out, the rest for training.
void SplitHeldOut(const std::vector<Sample>& all, int every, std::vector<Sample>& train, std::vector<Sample>& held_out);

// crane train's fit of a campaign: DeflectionSamples, every `held_out_every`-th pose held out,
// Train with `t` (its payload model for `payload_kg`), the info naming `source`. The one path from
// measurements to an estimator: crane train, crane calibrate --evaluate and the self-calibrated
// studies (studies/self_calibration.h). Throws InputError naming `source` when fewer than 10
// poses are left to train on.
DeflectionEstimator TrainOnCampaign(const std::vector<Measurement>& rows, double payload_kg, const std::string& source,
                                    TrainingOptions t = {}, int held_out_every = 7);

}  // namespace crane::controller
