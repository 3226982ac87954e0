#include "studies/self_calibration.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"

#include "controller/paper_parameters.h"
#include "sim/model.h"

namespace crane::studies {

CampaignOptions CampaignFor(const scenario::Calibration& c, const scenario::RunSpec& run, int jobs) {
  CampaignOptions o;
  o.points = c.points;
  o.payload_kg = controller::kNominalPayloadKg;  // the laboratory's calibration payload
  o.jobs = jobs;
  if (c.campaign == "realistic") {
    o = RealisticCampaign(o, run.sensors);
    o.drive_settle_s = c.settle_s;
    o.read_s = c.read_s;
    o.seed = run.sensors.seed;  // the crane's own noise
  } else {
    o.settle_s = c.settle_s;
  }
  return o;
}

SelfCalibration CalibrateOnItself(const mjModel* plant, const scenario::RunSpec& run, const scenario::Calibration& c,
                                  const std::string& source, int jobs) {
  using Clock = std::chrono::steady_clock;
  const CampaignOptions o = CampaignFor(c, run, jobs);
  SelfCalibration s;
  auto t0 = Clock::now();
  s.rows = RunCampaign(plant, run.overrides, o);
  auto t1 = Clock::now();
  controller::TrainingOptions t;
  t.jobs = jobs;
  s.estimator = controller::TrainOnCampaign(s.rows, o.payload_kg, source, t);
  s.campaign_s = std::chrono::duration<double>(t1 - t0).count();
  s.training_s = std::chrono::duration<double>(Clock::now() - t1).count();
  return s;
}

std::string CalibrationKey(const scenario::Scenario& sc) {
  scenario::Scenario k;  // defaults everywhere but the plant, its transducers and the campaign
  k.model_path = sc.model_path.empty() ? sim::DefaultModelPath() : sc.model_path;
  k.run.overrides = sc.run.overrides;
  k.run.plugin_overrides = sc.run.plugin_overrides;
  k.run.sensors = sc.run.sensors;
  k.calibration = sc.calibration;
  return scenario::ScenarioYaml(k);
}

namespace {

// FNV-1a, 64 bits: a stable name for a key on every platform (std::hash is not).
std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string ReadWhole(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

Calibrated CalibrateInto(const mjModel* m, const scenario::Scenario& sc, const std::string& key,
                         const std::string& folder, int jobs) {
  namespace fs = std::filesystem;
  const std::string id = fmt::format("crane-{:012x}", Fnv1a(key) >> 16);
  const std::string dir = folder + "/" + id;
  const std::string csv = dir + "/campaign.csv", weights = dir + "/estimator.json", key_file = dir + "/key.yaml";
  Calibrated c;
  double campaign_s = 0.0, training_s = 0.0;
  const bool files = !folder.empty();
  const bool resumed = files && fs::exists(weights) && fs::exists(key_file) && ReadWhole(key_file) == key;
  if (!files) {
    auto s = CalibrateOnItself(m, sc.run, sc.calibration, "the campaign on this crane", jobs);
    c.estimator = std::move(s.estimator);
    campaign_s = s.campaign_s;
    training_s = s.training_s;
  } else if (resumed) {
    c.estimator = controller::DeflectionEstimator::Load(weights);
  } else {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw IoError(fmt::format("{}: cannot create the calibration's folder: {}", dir, ec.message()));
    io::WriteFileAtomically(key_file, key);
    auto s = CalibrateOnItself(m, sc.run, sc.calibration, csv, jobs);
    controller::WriteCampaign(csv, s.rows);
    s.estimator.Save(weights);  // last: the calibration is complete
    c.estimator = std::move(s.estimator);
    campaign_s = s.campaign_s;
    training_s = s.training_s;
  }
  const auto& info = c.estimator.info();
  c.row = {{"id", id},
           {"campaign", sc.calibration.campaign},
           {"points", sc.calibration.points},
           {"campaign_csv", files ? nlohmann::ordered_json(csv) : nlohmann::ordered_json(nullptr)},
           {"weights", files ? nlohmann::ordered_json(weights) : nlohmann::ordered_json(nullptr)},
           {"campaign_s", campaign_s},
           {"training_s", training_s},
           {"fit_held_out_rms_mm", info.held_out_rms_mm},
           {"fit_held_out_max_mm", info.held_out_max_mm},
           {"training_rms_mm", info.training_rms_mm},
           {"resumed", resumed}};
  return c;
}

}  // namespace crane::studies
