// One case's metrics against its reference runs (studies/lockstep.h's UnloadedReference and
// UncompensatedReference): a batch row, and the `metrics` of `crane run FILE.yaml`'s summary.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "studies/lockstep.h"
#include "studies/run_metrics.h"

namespace crane::studies {

// A reference run's results that a case's metrics need.
struct Reference {
  double final_z = NAN;  // [m]
  std::vector<double> time, tip_x, tip_z;  // for the motion's metrics [s, m]
  DecayFit decay;
  metrics::RunVerdict verdict = metrics::Failed(metrics::Verdict::kFaulted, "the reference run could not run");
};
// What a reference run's result leaves for the metrics (`spec`: the reference's own).
Reference ReferenceOf(const RunResult& r, const RunSpec& spec);

// A case's verdict and metrics into `row` (the keys of RowMetrics(), studies/spec.h, and ok,
// verdict, verdict_reason, failure, null_reasons); a metric that cannot be determined is null,
// with its reason in null_reasons. `uncompensated`: given when the case has a compensator.
void FillRow(nlohmann::ordered_json& row, const RunResult& r, const RunSpec& spec, const Reference& unloaded,
             const std::optional<Reference>& uncompensated);

}  // namespace crane::studies
