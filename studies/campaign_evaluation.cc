#include "studies/campaign_evaluation.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "controller/estimator/training.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parallel.h"
#include "scenario/scenario.h"
#include "studies/lockstep.h"
#include "studies/run_metrics.h"
#include "studies/experiments.h"

namespace crane::studies {

using nlohmann::ordered_json;

namespace {

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json Describe(const CampaignOptions& c) {
  ordered_json j = {{"points", c.points},       {"first", c.first},
                    {"payload_kg", c.payload_kg}, {"drive", c.drive},
                    {"settle_s", c.drive ? c.drive_settle_s : c.settle_s}};
  if (c.drive) j["load_ramp_s"] = c.load_ramp_s;
  j["read_s"] = c.read_s;
  j["sensors"] = {{"position_noise_m", c.sensors.position_noise},
                  {"position_resolution_m", c.sensors.position_resolution},
                  {"position_bias_m", c.sensors.position_bias},
                  {"pressure_noise_pa", c.sensors.pressure_noise},
                  {"pressure_resolution_pa", c.sensors.pressure_resolution},
                  {"pressure_bias_a_pa", c.sensors.pressure_bias.a},
                  {"pressure_bias_b_pa", c.sensors.pressure_bias.b},
                  {"delay_s", c.sensors.delay}};
  j["tracker"] = {
      {"noise_m", c.tracker.noise}, {"noise_per_m", c.tracker.noise_per_m}, {"station_m", c.tracker.station}};
  j["seed"] = c.seed;
  return j;
}

}  // namespace

std::string RealisticSensorsFile() { return scenario::ScenarioDir() + "/realistic/lab-path.yaml"; }

ordered_json EvaluateCampaigns(const EvaluationOptions& o, const std::function<void(const std::string&)>& progress) {
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  auto clock = std::chrono::steady_clock::now();
  auto lap = [&] {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - clock).count();
    clock = now;
    return std::round(s * 100) / 100;
  };
  ordered_json wall = ordered_json::object();

  // The truth: other poses, placed at rest, read exactly.
  CampaignOptions h;
  h.points = o.held_out_points;
  h.first = o.held_out_first;
  h.payload_kg = o.ideal.payload_kg;
  h.settle_s = o.ideal.settle_s;
  h.lo = o.ideal.lo;
  h.hi = o.ideal.hi;
  h.jobs = o.jobs;
  say("held-out poses");
  const auto held_rows = RunCampaign(o.model_path, h);
  const std::string held_csv = o.out_dir + "/held_out.csv";
  controller::WriteCampaign(held_csv, held_rows);
  const auto truth = controller::DeflectionSamples(held_rows, h.payload_kg, held_csv);
  wall["held_out_campaign_s"] = lap();

  struct Candidate {
    std::string name;
    const CampaignOptions* campaign;
    std::string csv, weights;
    std::optional<controller::DeflectionEstimator> estimator;
  };
  std::vector<Candidate> candidates = {{"noise-free", &o.ideal, o.out_dir + "/campaign_ideal.csv",
                                        o.out_dir + "/estimator_ideal.json", std::nullopt},
                                       {"realistic", &o.realistic, o.out_dir + "/campaign_realistic.csv",
                                        o.out_dir + "/estimator_realistic.json", std::nullopt}};
  ordered_json estimators = ordered_json::array();
  for (auto& c : candidates) {
    CampaignOptions co = *c.campaign;
    co.jobs = o.jobs;
    say(fmt::format("{} campaign ({} poses)", c.name, co.points));
    const auto rows = RunCampaign(o.model_path, co);
    controller::WriteCampaign(c.csv, rows);
    wall[c.name + "_campaign_s"] = lap();
    say(fmt::format("training on the {} campaign", c.name));
    // From the file as written, as `crane train --campaign` reads it: the same estimator to the last digit.
    c.estimator = controller::TrainOnCampaign(controller::ReadCampaign(c.csv), co.payload_kg, c.csv);
    c.estimator->Save(c.weights);
    wall[c.name + "_training_s"] = lap();
    const auto err = controller::Evaluate(*c.estimator, truth);
    const auto& info = c.estimator->info();
    estimators.push_back({{"name", c.name},
                          {"campaign", Describe(co)},
                          {"campaign_csv", c.csv},
                          {"weights", c.weights},
                          {"held_out_rms_mm", err.rms_mm},
                          {"held_out_max_mm", err.max_mm},
                          {"fit_held_out_rms_mm", info.held_out_rms_mm},
                          {"fit_held_out_max_mm", info.held_out_max_mm},
                          {"training_rms_mm", info.training_rms_mm}});
  }

  // The laboratory path with ideal transducers: crane experiment lab-path --weights.
  for (size_t i = 0; i < candidates.size(); ++i) {
    say(fmt::format("lab path with the {} estimator", candidates[i].name));
    ExperimentOptions e;
    e.name = "lab-path";
    e.model_path = o.model_path;
    e.weights_path = candidates[i].weights;
    e.jobs = o.jobs;
    const auto r = RunExperiment(e);
    estimators[i]["lab_path"] = {{"reduction_pct", r.summary["reduction_pct"]},
                                 {"residual_mm", r.summary["static_deflection_mm"]["compensated"]},
                                 {"uncompensated_mm", r.summary["static_deflection_mm"]["uncompensated"]},
                                 {"ok", r.ok}};
  }
  wall["lab_path_s"] = lap();

  // The same path on the realistic transducers (scenarios/realistic/lab-path.yaml).
  say("lab path on realistic transducers");
  const auto sc = scenario::LoadScenario(RealisticSensorsFile());
  const std::string model = sc.model_path.empty() ? o.model_path : sc.model_path;
  std::vector<RunSpec> specs = {UnloadedReference(sc.run), UncompensatedReference(sc.run), sc.run, sc.run};
  std::vector<RunResult> runs(specs.size());
  ParallelFor(static_cast<int>(specs.size()), o.jobs, [&](int i, int) {
    runs[i] = RunLockstep(model, specs[i], i >= 2 ? &*candidates[i - 2].estimator : nullptr, "");
  });
  const double unc = StaticDeflectionMm(FinalTipZ(runs[1]), FinalTipZ(runs[0]));
  for (size_t i = 0; i < candidates.size(); ++i) {
    const double comp = StaticDeflectionMm(FinalTipZ(runs[2 + i]), FinalTipZ(runs[0]));
    estimators[i]["lab_path_realistic"] = {
        {"reduction_pct", Number(ReductionPct(comp, unc))},
        {"residual_mm", Number(comp)},
        {"uncompensated_mm", Number(unc)},
        {"ok", runs[0].verdict.ok() && runs[1].verdict.ok() && runs[2 + i].verdict.ok()}};
  }
  wall["lab_path_realistic_s"] = lap();

  // Which is better, figure by figure (lower error, higher reduction).
  auto get = [&](int i, const char* a, const char* b = nullptr) {
    const auto& v = b ? estimators[i][a][b] : estimators[i][a];
    return v.is_number() ? v.get<double>() : NAN;
  };
  std::vector<std::string> worse;
  if (get(1, "held_out_rms_mm") > get(0, "held_out_rms_mm")) worse.push_back("held-out RMS");
  if (get(1, "held_out_max_mm") > get(0, "held_out_max_mm")) worse.push_back("held-out max");
  if (!(get(1, "lab_path", "reduction_pct") >= get(0, "lab_path", "reduction_pct")))
    worse.push_back("lab path (ideal)");
  if (!(get(1, "lab_path_realistic", "reduction_pct") >= get(0, "lab_path_realistic", "reduction_pct")))
    worse.push_back("lab path (realistic)");
  std::string verdict;
  if (worse.empty()) {
    verdict = "the realistic campaign's estimator is no worse on any figure";
  } else {
    verdict = "the realistic campaign's estimator is worse on: ";
    for (size_t i = 0; i < worse.size(); ++i) verdict += (i ? ", " : "") + worse[i];
  }

  // The spec (issue 23): what a laboratory's campaign must deliver against the
  // noise-free one for its estimator to be the one a user can trust.
  const double rms_ratio = get(1, "held_out_rms_mm") / get(0, "held_out_rms_mm");
  const double lab_points = get(1, "lab_path", "reduction_pct") - get(0, "lab_path", "reduction_pct");
  const bool meets = rms_ratio <= 1.0 + kRealisticRmsMargin && lab_points >= -kRealisticLabPoints;
  ordered_json spec = {{"held_out_rms_ratio", Number(rms_ratio)},
                       {"held_out_rms_ratio_max", 1.0 + kRealisticRmsMargin},
                       {"lab_path_points", Number(lab_points)},
                       {"lab_path_points_min", -kRealisticLabPoints},
                       {"met", meets}};

  ordered_json out;
  out["held_out"] = {
      {"points", h.points}, {"first", h.first}, {"csv", held_csv}, {"truth", "placed at rest, read exactly"}};
  out["lab_path_realistic_scenario"] = RealisticSensorsFile();
  out["estimators"] = estimators;
  out["worse"] = worse;
  out["verdict"] = verdict;
  out["spec"] = spec;
  out["wall_s"] = wall;
  out["file"] = o.out_dir + "/evaluation.json";
  io::WriteFileAtomically(o.out_dir + "/evaluation.json", out.dump(2) + "\n");
  return out;
}

}  // namespace crane::studies
