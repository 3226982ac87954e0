// A random sweep's sensitivity to each of its ranges, one key at a time: for every random key,
// the sweep's first `count` draws of that key alone (every other at the base's value), and the
// same draws of all keys together; per run the verdicts, the cases out of spec and the spec'd
// metrics' distribution (crane batch --one-at-a-time; docs/scenario.md, "Sensitivity").
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/batch.h"

namespace crane::studies {

struct SensitivityRow {
  std::string key;           // the random key drawn, or "(all)"
  std::string distribution;  // "uniform [0.9, 1.1]"; "" for (all)
  int cases = 0, out_of_spec = 0;
  nlohmann::ordered_json verdicts;                 // {verdict: cases}, the batch's summary.json's
  nlohmann::ordered_json metrics =
      nlohmann::ordered_json::object();            // each metric the spec bounds: the batch's statistics
  std::map<std::string, double> below_min_share;   // share of the metric's values below the spec's min
};

struct SensitivityReport {
  std::string sweep;
  std::vector<SensitivityRow> rows;  // the keys in the sweep's order, then (all)
  std::string csv, json;             // sensitivity.csv, sensitivity.json in the output folder
};

// Runs the batches into out_dir/<key>/ and out_dir/all/ (resumable as every batch is) and
// writes the tables atomically. count 0: the sweep's own count. Throws InputError for a
// sweep without a random block.
SensitivityReport RunSensitivity(const std::string& sweep_path, size_t count, const BatchOptions& o);

}  // namespace crane::studies
