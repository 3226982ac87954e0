// A batch's sweep: the cases from the sweep language (scenario/sweep.h) and the acceptance,
// `spec:`, read here beside the metrics it bounds (studies/spec.h).
#include <yaml-cpp/yaml.h>

#include "studies/batch.h"

namespace crane::studies {
namespace {

Sweep WithSpec(scenario::Sweep cases, const YAML::Node& n) {  // n: the file, already read as a sweep
  Sweep s;
  static_cast<scenario::Sweep&>(s) = std::move(cases);
  if (n["spec"]) s.spec = ParseSpec(s.file, n["spec"]);
  return s;
}

}  // namespace

Sweep ParseSweep(const std::string& text, const std::string& path, size_t max_cases, const SweepOptions& options) {
  scenario::Sweep cases = scenario::ParseSweepCases(text, path, max_cases, options);
  return WithSpec(std::move(cases), YAML::Load(text));
}

Sweep LoadSweep(const std::string& path, const SweepOptions& options) {
  scenario::Sweep cases = scenario::LoadSweepCases(path, options);
  return WithSpec(std::move(cases), YAML::LoadFile(path));
}

}  // namespace crane::studies
