// crane calibrate: the virtual laser-tracker campaign (section 3.1) on the
// simulated crane, written as a real campaign would be recorded; optionally
// the laboratory's way (driven, noisy transducers and tracker), and the
// comparison of estimators trained on the two (--evaluate).
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>

#include "apps/cli.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/virtual_campaign.h"
#include "studies/campaign_evaluation.h"
#include "controller/paper_parameters.h"

namespace crane::apps {

namespace {
struct Options {
  std::string out = "campaign.csv", model, sensors, evaluate;
  int points = 400, first = 1, jobs = 0, held_out = 200, held_out_first = 1001;
  double payload = controller::kNominalPayloadKg, settle = 2.0;
  bool realistic = false, drive = false, json = false;
  // Given or not (a NaN given is a bad value, not an absent one).
  double tracker_noise = 0, tracker_noise_per_m = 0, read = 0, drive_settle = 0, load_ramp = 0;
  bool has_tracker_noise = false, has_tracker_noise_per_m = false, has_read = false, has_drive_settle = false,
       has_load_ramp = false;
  std::uint64_t seed = 1;
};

void Check(bool ok, const std::string& option, double v, const char* range) {
  if (!ok) throw InputError(fmt::format("{} {}: must be in {}", option, v, range));
}

// The campaign the options ask for (validated: a bad value names its option).
studies::CampaignOptions CampaignFrom(const Options& o, bool realistic) {
  studies::CampaignOptions c;
  c.points = o.points;
  c.first = o.first;
  c.payload_kg = o.payload;
  c.settle_s = o.settle;
  c.jobs = o.jobs;
  c.seed = o.seed;
  if (realistic) {
    const std::string file = o.sensors.empty() ? studies::RealisticSensorsFile() : o.sensors;
    c = studies::RealisticCampaign(c, scenario::LoadScenario(file).run.sensors);
  } else if (!o.sensors.empty()) {
    c.sensors = scenario::LoadScenario(o.sensors).run.sensors;
  }
  if (o.drive) c.drive = true;
  if (o.has_tracker_noise) {
    Check(o.tracker_noise >= 0.0 && o.tracker_noise <= 0.01, "--tracker-noise", o.tracker_noise, "[0, 0.01] m");
    c.tracker.noise = o.tracker_noise;
  }
  if (o.has_tracker_noise_per_m) {
    Check(o.tracker_noise_per_m >= 0.0 && o.tracker_noise_per_m <= 1e-3, "--tracker-noise-per-m", o.tracker_noise_per_m,
          "[0, 0.001] m/m");
    c.tracker.noise_per_m = o.tracker_noise_per_m;
  }
  if (o.has_read) {
    Check(o.read >= 0.0 && o.read <= 60.0, "--read", o.read, "[0, 60] s");
    c.read_s = o.read;
  }
  if (o.has_drive_settle) {
    Check(o.drive_settle >= 0.0 && o.drive_settle <= 600.0, "--drive-settle", o.drive_settle, "[0, 600] s");
    c.drive_settle_s = o.drive_settle;
  }
  if (o.has_load_ramp) {
    Check(o.load_ramp >= 0.0 && o.load_ramp <= 60.0, "--load-ramp", o.load_ramp, "[0, 60] s");
    c.load_ramp_s = o.load_ramp;
  }
  return c;
}

std::string Mm(double v) { return std::isfinite(v) ? fmt::format("{:8.3f}", v) : std::string("       -"); }
std::string Pct(double v) { return std::isfinite(v) ? fmt::format("{:8.2f}", v) : std::string("       -"); }

}  // namespace

Action AddCalibrate(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--csv", o->out, "Campaign CSV to write")->capture_default_str();
  DeprecatedOption(sub, "--out", "--csv", o->out);
  sub.add_option("--points", o->points, "Poses over the workspace")
      ->capture_default_str()
      ->check(CLI::Range(4, 100000));
  sub.add_option("--first", o->first, "Halton index of the first pose (another range: a held-out set)")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  sub.add_option("--payload", o->payload, "Payload [kg]")->capture_default_str()->check(CLI::Range(1.0, 5000.0));
  sub.add_option("--settle", o->settle, "Rest before each reading, placed at rest [s]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 600.0));
  sub.add_option("--model", o->model, "MJCF file of the crane (default: the shipped one)");
  sub.add_option("--jobs", o->jobs, "Worker threads (default: one per core)")->check(CLI::NonNegativeNumber);
  sub.add_flag("--realistic", o->realistic,
               "The laboratory's campaign: --drive, the transducers of --sensors (default: "
               "scenarios/realistic/lab-path.yaml), the AT960-class tracker (7.5 um + 3 um/m), --read 5");
  sub.add_flag("--drive", o->drive,
               "Drive each pose with the position controller from the previous one instead of placing the crane there");
  sub.add_option("--sensors", o->sensors, "Scenario file whose `sensors` block gives the transducers (default: ideal)");
  // Options whose absence means "the mode's default" (o outlives the parser: the action holds it).
  auto given = [&sub](const char* flag, double& value, bool& has, const std::string& help) {
    sub.add_option_function<double>(flag, [&value, &has](double v) { value = v, has = true; }, help);
  };
  given("--tracker-noise", o->tracker_noise, o->has_tracker_noise,
        "Tracker's standard deviation per coordinate at zero distance [m]");
  given("--tracker-noise-per-m", o->tracker_noise_per_m, o->has_tracker_noise_per_m,
        "Its growth per metre of distance to the reflector [m/m]");
  given("--read", o->read, o->has_read, "Average each reading over this window, a sample per 10 ms [s] (0: one)");
  given("--drive-settle", o->drive_settle, o->has_drive_settle, "Driven: hold before each reading [s] (default: 10)");
  given("--load-ramp", o->load_ramp, o->has_load_ramp, "Driven: the payload lifted over this long [s] (default: 2)");
  sub.add_option("--seed", o->seed, "Seed of the transducer and tracker noise")->capture_default_str();
  sub.add_option(
      "--evaluate", o->evaluate,
      "Compare estimators trained on the noise-free and the realistic campaign (held-out poses, the lab "
      "path ideal and realistic); writes campaigns, held-out set, weights and evaluation.json into this folder");
  sub.add_option("--held-out", o->held_out, "--evaluate: held-out poses")
      ->capture_default_str()
      ->check(CLI::Range(4, 100000));
  sub.add_option("--held-out-first", o->held_out_first, "--evaluate: their first Halton index")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000000));
  sub.add_flag("--json", o->json, "--evaluate: print the comparison as JSON");
  return [o]() -> int {
    const std::string model = o->model.empty() ? sim::DefaultModelPath() : o->model;
    const bool tty = isatty(fileno(stderr));
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    if (!o->evaluate.empty()) {
      studies::EvaluationOptions e;
      e.ideal = CampaignFrom(*o, false);
      e.ideal.sensors = {};  // the noise-free campaign is today's whatever the options
      e.ideal.tracker = {};
      e.ideal.drive = false;
      e.ideal.read_s = 0.0;
      e.realistic = CampaignFrom(*o, true);
      e.held_out_points = o->held_out;
      e.held_out_first = o->held_out_first;
      e.model_path = model;
      e.out_dir = o->evaluate;
      e.jobs = o->jobs;
      auto progress = [&](const std::string& what) {
        if (tty) fmt::print(stderr, "calibrate --evaluate: {} ({:.0f} s)\n", what, elapsed());
      };
      const auto r = studies::EvaluateCampaigns(e, progress);
      if (o->json) {
        fmt::print("{}\n", r.dump(2));
        return 0;
      }
      fmt::print("estimators on {} held-out poses (Halton {}-{}, placed at rest and read exactly: the truth)\n",
                 o->held_out, o->held_out_first, o->held_out_first + o->held_out - 1);
      fmt::print("  {:10} {:>9} {:>9} {:>9} {:>9}   {:>9} {:>9}   {:>9} {:>9}\n", "campaign", "RMS [mm]", "max [mm]",
                 "fit RMS", "fit max", "lab [%]", "lab [mm]", "real [%]", "real [mm]");
      for (const auto& est : r["estimators"]) {
        auto num = [&](const char* a, const char* b = nullptr) {
          const auto& v = b ? est[a][b] : est[a];
          return v.is_number() ? v.get<double>() : NAN;
        };
        fmt::print("  {:10} {} {} {} {}   {} {}   {} {}\n", est["name"].get<std::string>(), Mm(num("held_out_rms_mm")),
                   Mm(num("held_out_max_mm")), Mm(num("fit_held_out_rms_mm")), Mm(num("fit_held_out_max_mm")),
                   Pct(num("lab_path", "reduction_pct")), Mm(num("lab_path", "residual_mm")),
                   Pct(num("lab_path_realistic", "reduction_pct")), Mm(num("lab_path_realistic", "residual_mm")));
      }
      fmt::print("  (fit: crane train's every-7th pose of its own campaign; lab: `crane experiment lab-path`, ideal "
                 "sensors; real: {})\n  verdict: {}\n",
                 r["lab_path_realistic_scenario"].get<std::string>(), r["verdict"].get<std::string>());
      const auto& spec = r["spec"];
      fmt::print("  spec (held-out RMS at most {:.2f} x, lab path at most {:.1f} points below): {:.3f} x, {:+.2f} "
                 "points: {}\n  wrote {}/ in {:.1f} s\n",
                 spec["held_out_rms_ratio_max"].get<double>(), -spec["lab_path_points_min"].get<double>(),
                 spec["held_out_rms_ratio"].is_number() ? spec["held_out_rms_ratio"].get<double>() : NAN,
                 spec["lab_path_points"].is_number() ? spec["lab_path_points"].get<double>() : NAN,
                 spec["met"].get<bool>() ? "met" : "NOT met", o->evaluate, elapsed());
      return 0;
    }
    const studies::CampaignOptions c = CampaignFrom(*o, o->realistic);
    auto progress = [&](int done, int total) {
      if (!tty) return;
      const double s = elapsed();
      fmt::print(stderr, "\rcalibrate: {}/{} poses, {:.0f} s left   ", done, total, s / done * (total - done));
      if (done == total) fmt::print(stderr, "\n");
    };
    const auto rows = studies::RunCampaign(model, c, progress);
    controller::WriteCampaign(o->out, rows);
    fmt::print("wrote {}: {} poses, each without and with {} kg{}, in {:.1f} s\n", o->out, o->points, o->payload,
               c.Realistic() ? fmt::format(" ({}{}{}{})", c.drive ? "driven" : "placed at rest",
                                           c.sensors.Ideal() ? "" : ", noisy transducers",
                                           c.tracker.Ideal() ? "" : ", noisy tracker",
                                           c.read_s > 0 ? fmt::format(", {:g} s windows", c.read_s) : "")
                             : "",
               elapsed());
    return 0;
  };
}

}  // namespace crane::apps
