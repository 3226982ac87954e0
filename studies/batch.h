// Headless batches: a sweep file names a base scenario and the keys to vary
// (lists, ranges, cartesian product, zip, random draws); every case runs in parallel on
// the compiled model of its plant, compiled once per distinct plant (each worker its own copy and state), each output
// is written atomically, a case already complete in the output folder is skipped, and --shard slices a sweep
// deterministically for Slurm arrays.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "scenario/sweep.h"
#include "studies/spec.h"

namespace crane::studies {

using scenario::LoadScenario;
using scenario::ParseScenario;
using scenario::Scenario;
using scenario::ScenarioYaml;
using scenario::SweepCase;
using scenario::SweepOptions;

// A sweep (the cases, scenario/sweep.h) and its acceptance (`spec:`; default verdict: settled).
struct Sweep : scenario::Sweep {
  Spec spec;
};

// The sweep file's cases (scenario::LoadSweepCases) and its spec (studies/spec.h); throws InputError
// naming the file, line and key.
Sweep LoadSweep(const std::string& path, const SweepOptions& options = {});
// The same from the sweep file's text (scenario::ParseSweepCases; `max_cases` as there).
Sweep ParseSweep(const std::string& text, const std::string& path, size_t max_cases = 100000,
                 const SweepOptions& options = {});

struct Shard {
  int index = 1, count = 1;  // 1-based: case i belongs to shard (i % count) + 1
  bool Owns(int case_index) const { return case_index % count == index - 1; }
};
// "I/N", or SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT (0- or 1-based as
// Slurm's --array gives them: min..max is mapped to 1..N), else 1/1.
Shard ParseShard(const std::string& text);

struct BatchOptions {
  std::string out_dir;
  int jobs = 0;  // 0: one per core
  Shard shard;
  // Where the cases' self-calibrations are kept and looked up (studies/self_calibration.h);
  // "": out_dir/calibrations. Two sweeps over the same cranes share them.
  std::string calibrations;
  std::function<void(int done, int failed, int total)> progress;
};

// What a batch's tables (summary.csv, summary.json) say, for a run and for a merge alike.
struct BatchTables {
  std::vector<std::string> out_of_spec;  // "case-0003: reason", in case order
  std::vector<std::string> statistics_out_of_spec;  // "p95 of motion_max_z_mm 12.3 > 10": the batch's own
  nlohmann::ordered_json statistics;  // studies::Statistics(rows), as in summary.json
  nlohmann::ordered_json verdicts;    // {verdict: cases}, as in summary.json
  std::string summary_csv, summary_json;
};

struct BatchReport : BatchTables {
  int total = 0, ran = 0, skipped = 0;
  int failed = 0;       // cases whose verdict is not settled
  int plants = 0;           // distinct plants (file and plugin overrides) among the shard's cases
  int models_compiled = 0;  // one per distinct plant the shard ran (not one per resumed plant)
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();  // one per case of the shard
};

BatchReport RunBatch(const Sweep& sweep, const BatchOptions& o);

struct MergeReport : BatchTables {
  std::string sweep;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  std::vector<std::string> missing, duplicates;
};
// Joins shard folders' case summaries into one table in out_dir.
MergeReport MergeBatches(const std::vector<std::string>& dirs, const std::string& out_dir);

}  // namespace crane::studies
