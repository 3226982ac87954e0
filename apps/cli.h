// Shared pieces of the crane CLI: errors that map to exit codes, and the
// subcommand registry (one file per subcommand).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "sim/paper_experiments.h"

namespace crane::apps {

// Bad usage or bad input: exit code 2 with the message.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A subcommand registers its options on `sub` and returns the action to run
// after parsing; the action returns the process exit code.
using Action = std::function<int()>;
Action AddKinematics(CLI::App& sub);
Action AddModelCheck(CLI::App& sub);
Action AddExperiment(CLI::App& sub);
Action AddCalibrate(CLI::App& sub);
Action AddTrain(CLI::App& sub);

Action AddRender(CLI::App& sub);
Action AddBatch(CLI::App& sub);
Action AddBatchMerge(CLI::App& sub);
Action AddDeploy(CLI::App& sub);
Action AddEcuSim(CLI::App& sub);
Action AddReplay(CLI::App& sub);
Action AddCanProxy(CLI::App& sub);

// The experiment's name and overrides, shared by `experiment` and `render`.
struct ExperimentArgs {
  std::string name, from, to, model, weights, out;
  double payload = NAN, duration = NAN, transition = NAN;
  int jobs = 0;
  std::string payload_adaptation;
};
void AddExperimentArgs(CLI::App& sub, ExperimentArgs& args);
// Validated (UsageError naming the value); out defaults to out/NAME.
sim::ExperimentOptions ExperimentOptionsFrom(const ExperimentArgs& args);
void PrintExperimentTable(const nlohmann::ordered_json& summary);

// Parses "a,b,c" into exactly n numbers; throws UsageError naming the option.
std::vector<double> ParseList(const std::string& option, const std::string& text, std::size_t n);

}  // namespace crane::apps
