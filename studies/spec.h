// A sweep's acceptance, `spec:` in the sweep file: bounds on the rows' metrics
// and the verdicts allowed. Each case passes or fails it; `crane batch` lists
// the cases out of spec and exits 1 when there is one. A sweep without `spec:`
// is held to `verdict: settled` (docs/scenario.md, "Specs").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "metrics/verdict.h"

namespace YAML {
class Node;
}

namespace crane::studies {

struct SpecBound {
  std::string metric;               // a row's metric (RowMetrics())
  std::optional<double> min, max;   // inclusive
};

// A bound on a statistic of the batch's cases, `METRIC: {p95: {max: X}}` (p5, median, p95, mean:
// studies/statistics.h): checked once on the whole batch, not case by case. A target such as "the
// p95 of the motion's max deviation at most 10 mm" is one.
struct SpecStatisticBound {
  std::string metric, statistic;
  std::optional<double> min, max;  // inclusive
};

struct Spec {
  std::vector<SpecBound> bounds;
  std::vector<SpecStatisticBound> statistics;
  std::vector<metrics::Verdict> verdicts{metrics::Verdict::kSettled};  // allowed
  bool explicit_spec = false;       // given in the sweep file (else the default)
};

// The numeric metrics of a batch row, in the tables' order.
const std::vector<std::string>& RowMetrics();

// Reads `spec:` ({METRIC: {min, max}}, verdict: NAME or [NAMES]); throws
// InputError naming the file, line and key.
Spec ParseSpec(const std::string& file, const YAML::Node& node);

// The reasons a row is out of spec, "; "-joined ("" when it meets the spec). A bounded metric that
// is null is out of spec, with the row's reason for the null.
std::string CheckSpec(const Spec& spec, const nlohmann::ordered_json& row);

// The reasons the batch's statistics (studies::Statistics) are out of spec, one each: "p95 of
// motion_max_z_mm 12.3 > 10". A bounded statistic with no value (every case null) is out of spec.
std::vector<std::string> CheckSpecStatistics(const Spec& spec, const nlohmann::ordered_json& statistics);

// The spec as JSON, for summary.json and the manifest; SpecFromJson reads it back (a merge of
// shards checks the statistics with the sweep's spec).
nlohmann::ordered_json SpecJson(const Spec& spec);
Spec SpecFromJson(const nlohmann::ordered_json& j);

}  // namespace crane::studies
