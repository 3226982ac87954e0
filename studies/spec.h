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

struct Spec {
  std::vector<SpecBound> bounds;
  std::vector<metrics::Verdict> verdicts{metrics::Verdict::kSettled};  // allowed
  bool explicit_spec = false;       // given in the sweep file (else the default)
};

// The numeric metrics of a batch row, in the tables' order.
const std::vector<std::string>& RowMetrics();

// Reads `spec:` ({METRIC: {min, max}}, verdict: NAME or [NAMES]); throws
// scenario::ScenarioError naming the file, line and key.
Spec ParseSpec(const std::string& file, const YAML::Node& node);

// The reasons a row is out of spec, "; "-joined ("" when it meets the spec). A bounded metric that
// is null is out of spec, with the row's reason for the null.
std::string CheckSpec(const Spec& spec, const nlohmann::ordered_json& row);

// The spec as JSON, for summary.json.
nlohmann::ordered_json SpecJson(const Spec& spec);

}  // namespace crane::studies
