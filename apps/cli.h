// Shared pieces of the crane CLI: errors that map to exit codes, and the
// subcommand registry (one file per subcommand).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "apps/cli_base.h"
#include "studies/experiments.h"

namespace crane::renders {
struct RenderOptions;
}

namespace crane::apps {

Action AddKinematics(CLI::App& sub);
Action AddModelCheck(CLI::App& sub);
Action AddExperiment(CLI::App& sub);
Action AddRun(CLI::App& sub);
// Renders (renders/render_experiment.h) and prints as `crane render` does; `layout` as written.
int RenderAndReport(renders::RenderOptions r, bool json, const std::string& layout);
Action AddCalibrate(CLI::App& sub);
Action AddTrain(CLI::App& sub);

Action AddRender(CLI::App& sub);
Action AddBatch(CLI::App& sub);
Action AddBatchMerge(CLI::App& sub);
Action AddEcuSim(CLI::App& sub);
Action AddStability(CLI::App& sub);
Action AddAdaptationLoop(CLI::App& sub);

// The experiment's name and overrides, shared by `experiment` and `render`.
struct ExperimentArgs {
  std::string name, from, to, model, weights, out;
  double payload = NAN, duration = NAN, transition = NAN, flex_scale = NAN;
  int jobs = 0;
  std::string payload_adaptation, identify;
};
void AddExperimentArgs(CLI::App& sub, ExperimentArgs& args);
// Validated (InputError naming the value); out defaults to out/NAME.
studies::ExperimentOptions ExperimentOptionsFrom(const ExperimentArgs& args);
void PrintExperimentTable(const nlohmann::ordered_json& summary);
// Runs `e`, draws the deflection plot into its out_dir, prints the table (or the summary as
// JSON); exit code 0 when the runs settled (studies::ExperimentReport::ok), else 1.
int RunAndReport(const studies::ExperimentOptions& e, bool json, const std::string& program);

}  // namespace crane::apps
