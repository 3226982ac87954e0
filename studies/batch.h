// Headless batches: a sweep file names a base scenario and the keys to vary
// (lists, ranges, cartesian product, zip, random draws); every case runs in parallel on
// the compiled model of its plant, compiled once per distinct plant (each worker its own copy and state), each output is
// written atomically, a case already complete in the output folder is
// skipped, and --shard slices a sweep deterministically for Slurm arrays.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.h"
#include "studies/spec.h"

namespace crane::studies {

using scenario::LineOf;
using scenario::LoadScenario;
using scenario::ParseScenario;
using scenario::Scenario;
using scenario::ScenarioError;
using scenario::ScenarioYaml;

struct SweepCase {
  std::string id;                                            // "case-0007"
  std::vector<std::pair<std::string, std::string>> varied;   // key path -> value as written
  Scenario scenario;
};

struct Sweep {
  std::string name, file;
  std::vector<std::string> varied_keys;  // the product's, the zip's, then the random block's
  std::vector<SweepCase> cases;
  std::optional<uint64_t> seed;  // the random block's, if it has one
  std::vector<std::pair<std::string, std::string>> random_keys;  // key -> "uniform [a, b]", in order
  Spec spec;                     // the acceptance (`spec:`; default verdict: settled)
};

// What a command line changes in a sweep's random block (crane batch --only, --count).
struct SweepOptions {
  std::string only;  // draw this random key alone; every other keeps the base's value
  size_t count = 0;  // the first `count` draws instead of the block's count (0: the block's)
};

// Reads, expands and validates every case before anything runs; throws
// ScenarioError naming the file, line and key.
Sweep LoadSweep(const std::string& path, const SweepOptions& options = {});
// The same from the sweep file's text; `path` names the file in messages and
// its folder is where the base scenario is looked up. `max_cases` is the
// limit (fuzz/sweep_fuzz.cc lowers it: under the sanitizers a case costs
// about 1 ms to expand, so a 40-byte range of 100000 cases stalls the fuzzer).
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
  int models_compiled = 0;  // one per distinct plant (file and plugin overrides) the shard ran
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
