// crane train: fits the deflection estimator (section 3.6) to a campaign.
#include <fmt/format.h>

#include <chrono>

#include "apps/cli.h"
#include "controller/estimator/campaign_file.h"
#include "controller/estimator/training.h"
#include "controller/paper_parameters.h"

namespace crane::apps {

namespace {
struct Options {
  std::string campaign, out = "estimator.json", method = "lm";
  double payload = controller::kNominalPayloadKg, lambda = 1e-4, eta = 1.0;
  int held_out_every = 7, iterations = 0, restarts = 1, members = 32, jobs = 0;
  unsigned seed = 1;
  bool json = false;
};
}  // namespace

Action AddTrain(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("campaign", o->campaign, "Campaign CSV (crane calibrate, or a real laser-tracker campaign)")
      ->required();
  sub.add_option("--weights-out", o->out, "Weights JSON to write")->capture_default_str();
  DeprecatedOption(sub, "--out", "--weights-out", o->out);
  sub.add_option("--method", o->method, "lm (Levenberg-Marquardt) or backprop (the paper's, eq. 44-51)")
      ->capture_default_str()
      ->check(CLI::IsMember({"lm", "backprop"}));
  sub.add_option("--payload", o->payload, "Payload of the loaded measurements [kg]")->capture_default_str();
  sub.add_option("--held-out-every", o->held_out_every,
                 "Hold out every k-th pose for the fit error (7: coprime with the campaign's Halton bases 2, 3, 5, so "
                 "the held-out poses spread over the box)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1000));
  sub.add_option("--lambda", o->lambda, "L2 regularization (eq. 50) [-]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  sub.add_option("--eta", o->eta, "Learning rate (backprop) [-]")->capture_default_str()->check(CLI::Range(1e-9, 1e3));
  sub.add_option("--iterations", o->iterations, "0: 400 (lm) or 300000 (backprop)")->check(CLI::NonNegativeNumber);
  // The paper's backpropagation is its single network: 32 members of 300000 iterations would be
  // about 11 minutes of CPU, so with --method backprop the default is 1.
  auto* members = sub.add_option("--members", o->members,
                                 "Networks in the ensemble, each from its own initial weights (1: the paper's single "
                                 "network; the default with --method backprop)")
                      ->capture_default_str()
                      ->check(CLI::Range(1, controller::DeflectionEstimator::kMaxMembers));
  sub.add_option("--restarts", o->restarts, "Initial weights tried per member, the best by its cost (lm)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  sub.add_option("--jobs", o->jobs, "Threads fitting members (default: one per core; the result does not depend on it)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--seed", o->seed, "Seed of the initial weights")->capture_default_str();
  sub.add_flag("--json", o->json, "Print the fit's errors as JSON");
  return [o, members]() -> int {
    if (o->method == "backprop" && members->count() == 0) o->members = 1;
    controller::TrainingOptions t;
    t.method =
        o->method == "lm" ? controller::TrainingMethod::kLevenbergMarquardt : controller::TrainingMethod::kBackprop;
    t.lambda = o->lambda;
    t.eta = o->eta;
    t.iterations = o->iterations;
    t.restarts = o->restarts;
    t.members = o->members;
    t.jobs = o->jobs;
    t.seed = o->seed;
    const auto rows = controller::ReadCampaign(o->campaign);
    const auto start = std::chrono::steady_clock::now();
    const auto e = controller::TrainOnCampaign(rows, o->payload, o->campaign, t, o->held_out_every);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& info = e.info();
    e.Save(o->out);
    if (o->json) {
      const nlohmann::ordered_json j = {{"method", info.method},
                                        {"members", info.members},
                                        {"training_points", info.training_points},
                                        {"iterations", info.iterations},
                                        {"wall_s", s},
                                        {"training_rms_mm", info.training_rms_mm},
                                        {"held_out_points", info.held_out_points},
                                        {"held_out_rms_mm", info.held_out_rms_mm},
                                        {"held_out_max_mm", info.held_out_max_mm},
                                        {"weights_file", o->out}};
      fmt::print("{}\n", j.dump(2));
      return 0;
    }
    fmt::print(
        "trained {} x {} on {} poses ({} iterations, {:.2f} s): training RMS {:.3f} mm; held out ({} poses) RMS "
        "{:.3f} mm, max {:.3f} mm\nwrote {}\n",
        info.members, info.method, info.training_points, info.iterations, s, info.training_rms_mm, info.held_out_points,
        info.held_out_rms_mm, info.held_out_max_mm, o->out);
    return 0;
  };
}

}  // namespace crane::apps
