#include "studies/batch.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <future>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "core/parallel.h"
#include "core/random.h"
#include "core/atomic_file.h"
#include "sim/model.h"
#include "sim/model_source.h"
#include "studies/paper_experiments.h"
#include "studies/row_metrics.h"
#include "studies/statistics.h"

namespace crane::studies {

using namespace crane::sim;  // the plant
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

void WriteAtomic(const std::string& path, const std::string& text) {
  io::WriteFileAtomically(path, text);
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The batch table: the varied keys, then the metrics.
// summary.json: {sweep, rows, verdicts, out_of_spec, statistics}; the statistics from studies/statistics.h.
// What it computed and wrote is the reports' BatchTables.
BatchTables WriteTables(const std::string& sweep, const ordered_json& rows, const std::vector<std::string>& keys,
                        const Spec& spec, const std::string& dir) {
  BatchTables t;
  std::vector<std::string> columns{"ok", "verdict", "verdict_reason", "in_spec", "spec_failures", "failure"};
  for (const auto& m : RowMetrics()) columns.push_back(m);
  columns.push_back("null_reasons");
  std::string csv = "case";
  for (const auto& k : keys) csv += "," + k;
  for (const auto& m : columns) csv += "," + m;
  csv += "\n";
  auto quoted = [](const std::string& s) {  // CSV: a field in quotes, quotes doubled
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (const auto& r : rows) {
    csv += r["case"].get<std::string>();
    for (const auto& k : keys) csv += "," + quoted(r["varied"].value(k, std::string()));
    for (const auto& m : columns) {
      const auto& v = r.contains(m) ? r[m] : ordered_json(nullptr);
      csv += ',';  // appended piecewise: "\"" + string + "\"" here set off GCC 12's false -Wrestrict
      if (m == "null_reasons" && v.is_object()) {
        std::string all;
        for (const auto& [k, why] : v.items()) all += (all.empty() ? "" : "; ") + k + ": " + why.get<std::string>();
        csv += quoted(all);
      } else if (v.is_string()) {
        csv += quoted(v.get<std::string>());
      } else if (!v.is_null()) {
        csv += v.dump();
      }
    }
    csv += "\n";
  }
  t.summary_csv = dir + "/summary.csv";
  t.summary_json = dir + "/summary.json";
  WriteAtomic(t.summary_csv, csv);
  // Cases per verdict, and the cases out of spec.
  t.verdicts = ordered_json::object();
  for (const char* v : {"settled", "limit_cycle", "diverged", "not_settled", "faulted"}) t.verdicts[v] = 0;
  for (const auto& r : rows) {
    const std::string v = r.value("verdict", std::string("faulted"));
    t.verdicts[v] = t.verdicts.value(v, 0) + 1;
    if (!r.value("in_spec", false)) {
      t.out_of_spec.push_back(fmt::format("{}: {}", r["case"].get<std::string>(), r.value("spec_failures", std::string("no spec result"))));
    }
  }
  t.statistics = Statistics(rows);
  t.statistics_out_of_spec = CheckSpecStatistics(spec, t.statistics);
  const ordered_json summary = {{"sweep", sweep},
                                {"rows", rows},
                                {"verdicts", t.verdicts},
                                {"out_of_spec", {{"count", t.out_of_spec.size()}, {"cases", t.out_of_spec},
                                                 {"statistics", t.statistics_out_of_spec}}},
                                {"statistics", t.statistics}};
  WriteAtomic(t.summary_json, summary.dump(2) + "\n");
  return t;
}

// A plant: its MJCF file and plugin overrides (the compiled model's; the rest of a run's
// overrides are set on each run's copy).
using PlantKey = std::pair<std::string, scenario::PluginOverrides>;
PlantKey PlantOf(const Scenario& sc) {
  return {sc.model_path.empty() ? DefaultModelPath() : sc.model_path, sc.run.plugin_overrides};
}

}  // namespace


BatchReport RunBatch(const Sweep& sweep, const BatchOptions& o) {
  BatchReport report;
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(sweep.cases.size()); ++i)
    if (o.shard.Owns(i)) mine.push_back(i);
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
    if (sc.run.controller.static_compensation) {
      const std::string w = sc.Weights();
      if (!estimators.count(w)) estimators[w] = std::make_unique<controller::DeflectionEstimator>(controller::DeflectionEstimator::Load(w));
    }
  }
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
  WriteAtomic(o.out_dir + "/manifest.json", manifest.dump(2) + "\n");

  std::vector<ordered_json> rows(mine.size());
  std::atomic<int> done{0}, failed{0}, skipped{0};
  std::mutex progress_mutex;
  // Reference runs (no payload, no compensator) by their resolved spec: each is run once, by the
  // first worker that needs it; the others wait for its final tip z, its verdict and, after an
  // impulse, the damping ratio of its decay.
  std::mutex reference_mutex;
  std::map<std::string, std::shared_future<Reference>> references;
  auto reference = [&](const mjModel* m, const Scenario& sc, const RunSpec& spec) {
    Scenario key_scenario;  // the plant (its file and overrides are in the YAML) and the run
    key_scenario.run = spec;
    key_scenario.model_path = PlantOf(sc).first;
    const std::string key = ScenarioYaml(key_scenario);
    std::promise<Reference> mine;
    std::shared_future<Reference> f;
    bool run_it = false;
    {
      std::lock_guard<std::mutex> lock(reference_mutex);
      auto it = references.find(key);
      if (it == references.end()) {
        f = references.emplace(key, mine.get_future().share()).first->second;
        run_it = true;
      } else {
        f = it->second;
      }
    }
    if (run_it) {
      try {
        const RunResult r = RunLockstep(m, spec, nullptr, "");
        mine.set_value(ReferenceOf(r, spec));
      } catch (const std::exception& e) {
        Reference ref;
        ref.verdict = metrics::Failed(metrics::Verdict::kFaulted, e.what());
        mine.set_value(ref);  // a reference that cannot run: the metrics are null
      }
    }
    return f.get();
  };
  // A case's own failure is its row's; a folder or file that cannot be written stops the batch
  // and keeps what is complete.
  try {
    ParallelFor(static_cast<int>(mine.size()), o.jobs, [&](int k, int) {
      const SweepCase& c = sweep.cases[mine[k]];
      const std::string dir = o.out_dir + "/" + c.id;
      const std::string yaml = ScenarioYaml(c.scenario);
      ordered_json row;
      const std::string summary_path = dir + "/summary.json";
      bool skip = false;
      if (fs::exists(summary_path)) {
        const auto old = ordered_json::parse(ReadAll(summary_path), nullptr, false);
        if (!old.is_discarded() && old.value("scenario_yaml", "") == yaml && old.contains("verdict")) {
          row = old;
          skip = true;
        }
      }
      if (!skip) {
        fs::create_directories(dir);
        WriteAtomic(dir + "/scenario.yaml", yaml);
        const auto& sc = c.scenario;
        const PlantKey plant = PlantOf(sc);
        const ModelCache::Shared model = models.Get(plant.first, plant.second);
        const mjModel* m = model.get();
        const controller::DeflectionEstimator* e = nullptr;
        if (sc.run.controller.static_compensation) e = estimators.at(sc.Weights()).get();
        RunResult r;
        try {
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
                Compensated(sc.run) ? std::optional<Reference>(reference(m, sc, UncompensatedReference(sc.run))) : std::nullopt);
        const std::string spec_failures = CheckSpec(sweep.spec, row);
        row["in_spec"] = spec_failures.empty();
        row["spec_failures"] = spec_failures.empty() ? ordered_json(nullptr) : ordered_json(spec_failures);
        row["scenario_yaml"] = yaml;
        WriteAtomic(summary_path, row.dump(2) + "\n");  // last: marks the case complete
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

MergeReport MergeBatches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  MergeReport m;
  std::map<std::string, ordered_json> rows;
  std::map<std::string, std::string> where;
  std::vector<std::string> keys;
  size_t total = 0;
  std::string sweep;
  ordered_json seed;  // the random block's seed, null without one: shards of other draws do not merge
  Spec spec;          // the sweep's, from the first manifest: the statistics are checked on the merge
  for (const auto& d : dirs) {
    const auto manifest = ordered_json::parse(ReadAll(d + "/manifest.json"), nullptr, false);
    if (manifest.is_discarded() || !manifest.is_object() || !manifest.contains("sweep") || !manifest.contains("cases") ||
        !manifest.contains("varied") || !manifest.contains("shard_cases")) {
      throw InputError(fmt::format("{}: no readable manifest.json (not a batch folder)", d));
    }
    if (sweep.empty()) {
      sweep = manifest["sweep"].get<std::string>();
      total = manifest["cases"].get<size_t>();
      keys = manifest["varied"].get<std::vector<std::string>>();
      seed = manifest.value("seed", ordered_json(nullptr));
      spec = SpecFromJson(manifest.value("spec", ordered_json(nullptr)));
    } else if (manifest["sweep"] != sweep || manifest["cases"].get<size_t>() != total) {
      throw InputError(fmt::format("{}: holds sweep '{}' ({} cases), not '{}' ({} cases)", d,
                                   manifest["sweep"].get<std::string>(), manifest["cases"].get<size_t>(), sweep, total));
    } else if (manifest.value("seed", ordered_json(nullptr)) != seed) {
      throw InputError(fmt::format("{}: holds sweep '{}' drawn with seed {}, not {}", d, sweep,
                                   manifest.value("seed", ordered_json(nullptr)).dump(), seed.dump()));
    }
    for (const auto& id : manifest["shard_cases"]) {
      const std::string c = id.get<std::string>();
      const auto row = ordered_json::parse(ReadAll(d + "/" + c + "/summary.json"), nullptr, false);
      if (row.is_discarded()) continue;  // not complete: reported missing below
      if (rows.count(c)) {
        m.duplicates.push_back(fmt::format("{} (in {} and {})", c, where[c], d));
        continue;
      }
      ordered_json shown = row;
      shown.erase("scenario_yaml");
      rows[c] = shown;
      where[c] = d;
    }
  }
  for (size_t i = 0; i < total; ++i) {
    const std::string c = fmt::format("case-{:04d}", i);
    if (rows.count(c)) m.rows.push_back(rows[c]); else m.missing.push_back(c);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", out_dir, ec.message()));
  m.sweep = sweep;
  static_cast<BatchTables&>(m) = WriteTables(sweep, m.rows, keys, spec, out_dir);
  return m;
}

}  // namespace crane::studies
