// crane run FILE.yaml: any scenario file, run with its reference runs (unloaded, and uncompensated
// when it has a compensator) and measured as a batch row is, with the named experiments' CSVs,
// summary, plots, table and exit codes. `crane run NAME` is `crane experiment NAME`.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "apps/cli.h"
#include "renders/render_experiment.h"

namespace crane::apps {

namespace {
struct RunArgs {
  std::string file, out;
  bool render = false, json = false;
  int jobs = 0;
};
}  // namespace

Action AddRun(CLI::App& sub) {
  auto o = std::make_shared<RunArgs>();
  sub.add_option("scenario", o->file,
                 "Scenario file (docs/scenario.md), or an experiment's name: lab-path, sim-path, impulse")
      ->required();
  sub.add_option("--out", o->out,
                 "Output folder for the CSVs, summary, plots (and video) (default: out/<scenario's name>)");
  sub.add_flag("--render", o->render, "Also render the comparison video and the plots, as `crane render` does");
  sub.add_flag("--json", o->json, "Print the summary as JSON");
  sub.add_option("--jobs", o->jobs, "Runs in parallel (default: one per core)")->check(CLI::NonNegativeNumber);
  sub.footer("Exit codes: 0 the scenario's run settled, 1 it did not (its CSVs, summary and plots are written all\n"
             "the same), 2 bad input (the file, line and key).");
  return [o]() -> int {
    const auto& names = studies::ExperimentNames();
    std::error_code ec;
    studies::ExperimentOptions e;
    if (!std::filesystem::exists(o->file, ec) && std::find(names.begin(), names.end(), o->file) != names.end()) {
      e.name = o->file;  // the named experiment
      e.out_dir = o->out.empty() ? "out/" + e.name : o->out;
    } else {
      e = studies::ScenarioExperiment(o->file, o->out);  // InputError: exit code 2, nothing written
      if (o->out.empty()) e.out_dir = "out/" + e.name;
    }
    e.jobs = o->jobs;
    if (!o->render) return RunAndReport(e, o->json, "crane run");
    renders::RenderOptions r;
    r.experiment = e;
    return RenderAndReport(r, o->json, "ghost");
  };
}

}  // namespace crane::apps
