#include "studies/batch.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fmt/format.h>
#include <future>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include "core/once_by_key.h"
#include "core/parallel.h"
#include "core/atomic_file.h"
#include "sim/model.h"
#include "sim/model_source.h"
#include "studies/experiments.h"
#include "studies/row_metrics.h"
#include "studies/batch_tables.h"
#include "studies/self_calibration.h"

namespace crane::studies {

using namespace crane::sim;  // the plant
using namespace batch_detail;  // WriteTables, ReadText
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

// A plant: its MJCF file and plugin overrides (the compiled model's; the rest of a run's
// overrides are set on each run's copy).
using PlantKey = std::pair<std::string, scenario::PluginOverrides>;
PlantKey PlantOf(const Scenario& sc) {
  return {sc.model_path.empty() ? DefaultModelPath() : sc.model_path, sc.run.plugin_overrides};
}

// Resuming: a case whose summary.json is complete (written last) for the same resolved
// scenario is not run again; its row is the one on disk.
std::optional<ordered_json> CompletedRow(const std::string& summary_path, const std::string& yaml) {
  if (!fs::exists(summary_path)) return std::nullopt;
  auto old = ordered_json::parse(ReadText(summary_path), nullptr, false);
  if (old.is_discarded() || old.value("scenario_yaml", "") != yaml || !old.contains("verdict")) return std::nullopt;
  return old;
}

}  // namespace

BatchReport RunBatch(const Sweep& sweep, const BatchOptions& o) {
  BatchReport report;
  // A shard owns whole cranes where the cases calibrate on their own crane (the cases of one
  // calibration, however many configurations and paths, run where it is), else single cases.
  std::vector<int> mine;
  std::map<std::string, int> calibration_ordinal;
  for (int i = 0; i < static_cast<int>(sweep.cases.size()); ++i) {
    int group = i;
    if (sweep.cases[i].scenario.calibration.On()) {
      const std::string key = CalibrationKey(sweep.cases[i].scenario);
      group = calibration_ordinal.emplace(key, static_cast<int>(calibration_ordinal.size())).first->second;
    }
    if (o.shard.Owns(group)) mine.push_back(i);
  }
  report.total = static_cast<int>(mine.size());

  // One compiled model per distinct plant (file and plugin overrides), shared read-only by the
  // cases and workers that run on it (each its own copy and state): every file parsed and every
  // override checked here, before any output; each plant compiled by the first worker that needs
  // it and released after its last case. One estimator per distinct weights file.
  ModelCache models;
  std::map<PlantKey, int> uses;  // the shard's cases per plant: when it reaches 0, the plant goes
  std::mutex uses_mutex;
  std::map<std::string, std::unique_ptr<controller::DeflectionEstimator>> estimators;
  for (int i : mine) {
    const auto& sc = sweep.cases[i].scenario;
    const PlantKey plant = PlantOf(sc);
    if (!uses[plant]++) models.Source(plant.first).Check(plant.second);
    if (sc.run.controller.static_compensation && !sc.calibration.On()) {
      const std::string w = sc.Weights();
      if (!estimators.count(w)) {
        estimators[w] = std::make_unique<controller::DeflectionEstimator>(controller::DeflectionEstimator::Load(w));
      }
    }
  }
  report.plants = static_cast<int>(uses.size());
  const int compiled_before = ModelsCompiled();

  // Everything is loaded: now the output folder, and what it holds.
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  ordered_json manifest = {{"sweep", sweep.name}, {"file", sweep.file}, {"cases", sweep.cases.size()},
                           {"shard", fmt::format("{}/{}", o.shard.index, o.shard.count)}, {"varied", sweep.varied_keys},
                           {"spec", SpecJson(sweep.spec)}};
  ordered_json ids = ordered_json::array();
  for (int i : mine) ids.push_back(sweep.cases[i].id);
  if (sweep.seed) manifest["seed"] = *sweep.seed;
  manifest["shard_cases"] = ids;
  io::WriteFileAtomically(o.out_dir + "/manifest.json", manifest.dump(2) + "\n");

  std::vector<ordered_json> rows(mine.size());
  std::atomic<int> done{0}, failed{0}, skipped{0};
  std::mutex progress_mutex;
  // Reference runs (no payload, no compensator) by their resolved spec: each is run once, by the
  // first worker that needs it; the others wait for its final tip z, its verdict and, after an
  // impulse, the damping ratio of its decay.
  OnceByKey<Reference> references;
  auto reference = [&](const mjModel* m, const Scenario& sc, const RunSpec& spec) {
    Scenario key_scenario;  // the plant (its file and overrides are in the YAML) and the run
    key_scenario.run = spec;
    key_scenario.model_path = PlantOf(sc).first;
    return references.Get(ScenarioYaml(key_scenario), [&] {
      try {
        return ReferenceOf(RunLockstep(m, spec, nullptr, ""), spec);
      } catch (const std::exception& e) {
        Reference ref;  // a reference that cannot run: the metrics are null
        ref.verdict = metrics::Failed(metrics::Verdict::kFaulted, e.what());
        return ref;
      }
    });
  };
  // Self-calibrations (studies/self_calibration.h) by their key, like the reference runs: each
  // crane's campaign and training once, by the first worker that needs it, kept in
  // OUT/calibrations/crane-HASH/ or --calibrations (the key, the campaign, the weights; a rerun, or
  // another sweep over the same cranes, reads them back). A calibration that fails fails each of its cases.
  const std::string calibrations_dir = o.calibrations.empty() ? o.out_dir + "/calibrations" : o.calibrations;
  OnceByKey<std::shared_ptr<const Calibrated>> calibrations;
  auto calibrated = [&](const mjModel* m, const Scenario& sc) {
    const std::string key = CalibrationKey(sc);
    return calibrations.Get(key, [&] {
      return std::make_shared<const Calibrated>(CalibrateInto(m, sc, key, calibrations_dir, 1));
    });
  };
  // A case's own failure is its row's; a folder or file that cannot be written stops the batch
  // and keeps what is complete.
  try {
    ParallelFor(static_cast<int>(mine.size()), o.jobs, [&](int k, int) {
      const SweepCase& c = sweep.cases[mine[k]];
      const std::string dir = o.out_dir + "/" + c.id;
      const std::string yaml = ScenarioYaml(c.scenario);
      const std::string summary_path = dir + "/summary.json";
      auto resumed = CompletedRow(summary_path, yaml);
      const bool skip = resumed.has_value();
      ordered_json row = skip ? std::move(*resumed) : ordered_json();
      if (!skip) {
        fs::create_directories(dir);
        io::WriteFileAtomically(dir + "/scenario.yaml", yaml);
        const auto& sc = c.scenario;
        const PlantKey plant = PlantOf(sc);
        const ModelCache::Shared model = models.Get(plant.first, plant.second);
        const mjModel* m = model.get();
        const controller::DeflectionEstimator* e = nullptr;
        std::shared_ptr<const Calibrated> cal;
        RunResult r;
        try {
          if (sc.calibration.On()) {
            cal = calibrated(m, sc);
            e = &cal->estimator;
          } else if (sc.run.controller.static_compensation) {
            e = estimators.at(sc.Weights()).get();
          }
          r = RunLockstep(m, sc.run, e, dir + "/run.csv");
        } catch (const std::exception& ex) {
          r.completed = false;
          r.failure = ex.what();
          r.verdict = metrics::Failed(metrics::Verdict::kFaulted, ex.what());
        }
        row["case"] = c.id;
        ordered_json varied;
        for (const auto& [key, value] : c.varied) varied[key] = value;
        row["varied"] = varied;
        FillRow(row, r, sc.run, reference(m, sc, UnloadedReference(sc.run)),
                Compensated(sc.run) ? std::optional<Reference>(reference(m, sc, UncompensatedReference(sc.run)))
                                    : std::nullopt);
        if (cal) row["calibration"] = cal->row;
        const std::string spec_failures = CheckSpec(sweep.spec, row);
        row["in_spec"] = spec_failures.empty();
        row["spec_failures"] = spec_failures.empty() ? ordered_json(nullptr) : ordered_json(spec_failures);
        row["scenario_yaml"] = yaml;
        io::WriteFileAtomically(summary_path, row.dump(2) + "\n");  // last: marks the case complete
      } else {
        ++skipped;
      }
      {
        std::lock_guard<std::mutex> lock(uses_mutex);
        const PlantKey plant = PlantOf(c.scenario);
        if (--uses[plant] == 0) models.Release(plant.first, plant.second);
      }
      if (!row.value("ok", false)) ++failed;
      rows[k] = row;
      const int n = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        o.progress(n, failed, report.total);
      }
    });
  } catch (const IoError& e) {
    throw IoError(fmt::format("{}: the batch stopped: {}", o.out_dir, e.what()));
  }
  report.models_compiled = ModelsCompiled() - compiled_before;
  report.skipped = skipped;
  report.failed = failed;
  report.ran = report.total - report.skipped;
  for (auto& r : rows) {
    ordered_json shown = r;
    shown.erase("scenario_yaml");
    report.rows.push_back(shown);
  }
  static_cast<BatchTables&>(report) = WriteTables(sweep.name, report.rows, sweep.varied_keys, sweep.spec, o.out_dir);
  return report;
}

}  // namespace crane::studies
