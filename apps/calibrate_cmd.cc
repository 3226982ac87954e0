// crane calibrate: the virtual laser-tracker campaign (section 3.1) on the
// simulated crane, written as a real campaign would be recorded.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>

#include "apps/cli.h"
#include "studies/campaign.h"
#include "sim/model.h"

namespace crane::apps {

namespace {
struct Options {
  std::string out = "campaign.csv", model;
  int points = 400, jobs = 0;
  double payload = 581.0, settle = 2.0;
};
}  // namespace

Action AddCalibrate(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--out", o->out, "Campaign CSV to write")->capture_default_str();
  sub.add_option("--points", o->points, "Poses over the workspace")->capture_default_str()->check(CLI::Range(4, 100000));
  sub.add_option("--payload", o->payload, "Payload [kg]")->capture_default_str()->check(CLI::Range(1.0, 5000.0));
  sub.add_option("--settle", o->settle, "Rest before each reading [s]")->capture_default_str()->check(CLI::Range(0.0, 600.0));
  sub.add_option("--model", o->model, "MJCF file of the crane (default: the shipped one)");
  sub.add_option("--jobs", o->jobs, "Worker threads (default: one per core)")->check(CLI::NonNegativeNumber);
  return [o]() -> int {
    studies::CampaignOptions c;
    c.points = o->points;
    c.payload_kg = o->payload;
    c.settle_s = o->settle;
    c.jobs = o->jobs;
    const bool tty = isatty(fileno(stderr));
    const auto start = std::chrono::steady_clock::now();
    auto progress = [&](int done, int total) {
      if (!tty) return;
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      fmt::print(stderr, "\rcalibrate: {}/{} poses, {:.0f} s left   ", done, total, s / done * (total - done));
      if (done == total) fmt::print(stderr, "\n");
    };
    const auto rows = studies::RunCampaign(o->model.empty() ? sim::DefaultModelPath() : o->model, c, progress);
    controller::WriteCampaign(o->out, rows);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print("wrote {}: {} poses, each without and with {} kg, in {:.1f} s\n", o->out, o->points, o->payload, s);
    return 0;
  };
}

}  // namespace crane::apps
