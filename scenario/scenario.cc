#include "scenario/scenario.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fmt/format.h>
#include <algorithm>

#include "scenario/document.h"

namespace crane::scenario {

int LineOf(const YAML::Node& n) { return std::max(1, n.Mark().line + 1); }

Scenario ParseScenario(const YAML::Node& node, const std::string& where, const std::string& base_dir) {
  try {
    return Resolve(ReadDocument(node, where), base_dir);  // every key through the table (scenario/keys.h)
  } catch (const YAML::Exception& e) {  // a shape the checks did not foresee
    throw InputError(fmt::format("{}:{}: {}", where, std::max(1, e.mark.line + 1), e.msg));
  }
}

std::string Scenario::Weights() const { return weights_path.empty() ? DefaultWeightsPath() : weights_path; }

std::optional<controller::DeflectionEstimator> EstimatorFor(const Scenario& s, const std::string& weights) {
  if (!s.run.controller.static_compensation) return std::nullopt;
  // A calibration needs the simulated crane (studies/self_calibration.h): crane run and crane batch do it.
  if (s.calibration.On() && weights.empty()) {
    throw InputError(fmt::format("{}: key 'calibration.campaign': '{}' calibrates the simulated crane "
                                 "(crane run, crane batch); here give the weights (--weights)",
                                 s.run.name, s.calibration.campaign),
                     "calibration.campaign");
  }
  return controller::DeflectionEstimator::Load(weights.empty() ? s.Weights() : weights);
}

Scenario LoadScenario(const std::string& path) {
  YAML::Node n;
  std::error_code ec;  // the non-throwing overload: a name too long for the OS is "cannot open", not filesystem_error
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(fmt::format("{}: cannot open the scenario file", path));
  }
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(fmt::format("{}: cannot open the scenario file", path));
  } catch (const YAML::Exception& e) {
    throw InputError(fmt::format("{}:{}: not valid YAML: {}", path, std::max(1, e.mark.line + 1), e.msg));
  }
  return ParseScenario(n, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace crane::scenario
