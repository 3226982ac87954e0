#include "sim/paper_experiments.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <mutex>
#include <thread>

#include "controller/kinematics/paper_paths.h"
#include "sim/model.h"

#ifndef CRANE_DATA_DIR
#error "CRANE_DATA_DIR must name the folder of the project's data"
#endif

namespace crane::sim {
namespace {

using nlohmann::ordered_json;
constexpr double kSettleWindow = 5.0;     // final value: mean over the last 5 s [s]
constexpr double kPathStart = 0.5;        // [s]
constexpr double kSpeedFraction = 0.75;   // peak path velocity over 1/k_ff
constexpr double kSettleAfterPath = 20.0; // [s]

controller::ControllerConfig Blocks(bool position, bool stat, bool dyn) {
  controller::ControllerConfig c;
  c.position_control = position;
  c.static_compensation = stat;
  c.dynamic_compensation = dyn;
  c.payload_adaptation = stat;
  return c;
}

RunSpec Run(const std::string& name, double payload, controller::ControllerConfig c, kinematics::CylinderPositions from,
            kinematics::CylinderPositions to, double duration, std::optional<Impulse> impulse) {
  RunSpec r;
  r.name = name;
  r.payload_kg = payload;
  r.controller = c;
  r.from = from;
  r.to = to;
  r.path_start = kPathStart;
  r.path_duration = PathDuration(from, to, kSpeedFraction);
  r.duration = duration;
  r.impulse = impulse;
  return r;
}

double Round(double v, int digits) {
  const double s = std::pow(10.0, digits);
  return std::round(v * s) / s;
}

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

std::vector<RunSpec> ExperimentRunsAsSpecified(const ExperimentOptions& o);

}  // namespace

std::string DefaultWeightsPath() { return std::string(CRANE_DATA_DIR) + "/estimator_581kg.json"; }

const std::vector<std::string>& ExperimentNames() {
  static const std::vector<std::string> names{"lab-path", "sim-path", "impulse"};
  return names;
}

std::vector<RunSpec> ExperimentRuns(const ExperimentOptions& o) {
  auto runs = ExperimentRunsAsSpecified(o);
  for (auto& r : runs) {
    if (o.transition) r.controller.SetTransition(*o.transition);
    if (o.payload_adaptation) r.controller.payload_adaptation = r.controller.static_compensation && *o.payload_adaptation;
  }
  return runs;
}

namespace {

std::vector<RunSpec> ExperimentRunsAsSpecified(const ExperimentOptions& o) {
  const double payload = o.payload_kg.value_or(581.0);
  if (o.name == "lab-path" || o.name == "sim-path") {
    const bool lab = o.name == "lab-path";
    const auto from = o.from.value_or(lab ? kinematics::kLabPathStart : kinematics::kSimPathStart);
    const auto to = o.to.value_or(lab ? kinematics::kLabPathEnd : kinematics::kSimPathEnd);
    const double path_end = kPathStart + PathDuration(from, to, kSpeedFraction);
    // Section 6: a load impulse at t = 20 s in every run.
    const std::optional<Impulse> impulse = lab ? std::nullopt : std::optional<Impulse>(Impulse{});
    const double duration = o.duration_s.value_or(lab ? path_end + kSettleAfterPath : std::max(40.0, path_end + 20.0));
    return {Run("no-payload", 0.0, Blocks(true, false, false), from, to, duration, impulse),
            Run("payload", payload, Blocks(true, false, false), from, to, duration, impulse),
            Run("compensated", payload, Blocks(true, true, true), from, to, duration, impulse)};
  }
  if (o.name == "impulse") {
    // Figure 29: position control off, only the dynamic compensator, at
    // Figure 15's pose (x_t 3.288 m); the load lifted at t = 2 s.
    auto pose = o.from.value_or(kinematics::CylinderPositions{kinematics::kLabPathStart.x_m,
                                                              kinematics::kLabPathStart.x_k, 3.288});
    const double duration = o.duration_s.value_or(20.0);
    const Impulse impulse{2.0, 0.1, 4000.0};
    return {Run("dynamic-off", payload, Blocks(false, false, false), pose, pose, duration, impulse),
            Run("dynamic-on", payload, Blocks(false, false, true), pose, pose, duration, impulse)};
  }
  throw ModelError(fmt::format("unknown experiment '{}' (one of lab-path, sim-path, impulse)", o.name));
}

}  // namespace

ExperimentReport RunExperiment(const ExperimentOptions& o, const std::vector<StepObserver>& observers) {
  const auto start = std::chrono::steady_clock::now();
  const auto specs = ExperimentRuns(o);
  const std::string model = o.model_path.empty() ? DefaultModelPath() : o.model_path;
  std::optional<controller::DeflectionEstimator> estimator;
  const bool needs_estimator =
      std::any_of(specs.begin(), specs.end(), [](const RunSpec& s) { return s.controller.static_compensation; });
  const std::string weights = o.weights_path.empty() ? DefaultWeightsPath() : o.weights_path;
  if (needs_estimator) {
    estimator = controller::DeflectionEstimator::Load(weights);
    const bool adapt =
        std::any_of(specs.begin(), specs.end(), [](const RunSpec& s) { return s.controller.payload_adaptation; });
    if (adapt && !estimator->payload_model()) {
      throw controller::EstimatorFileError(fmt::format(
          "{}: key 'payload_model': missing, payload adaptation needs it (or use --payload-adaptation off)", weights));
    }
  }

  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) throw ModelError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  }
  ExperimentReport report;
  report.runs.resize(specs.size());
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&] {
    for (int i = next++; i < static_cast<int>(specs.size()); i = next++) {
      try {
        const std::string csv = o.out_dir.empty() ? "" : fmt::format("{}/{}_{}.csv", o.out_dir, o.name, specs[i].name);
        report.runs[i] = RunLockstep(model, specs[i], estimator ? &*estimator : nullptr, csv,
                                     i < static_cast<int>(observers.size()) ? observers[i] : StepObserver{});
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, specs.size()); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);

  ordered_json& s = report.summary;
  s["experiment"] = o.name;
  s["model"] = model;
  if (needs_estimator) s["weights"] = weights;
  double simulated = 0.0;
  ordered_json runs = ordered_json::array();
  for (size_t i = 0; i < specs.size(); ++i) {
    const auto& r = report.runs[i];
    report.ok = report.ok && r.ok;
    simulated += r.simulated_s;
    ordered_json j = {{"name", r.name},
                      {"payload_kg", specs[i].payload_kg},
                      {"position_control", specs[i].controller.position_control},
                      {"static_compensation", specs[i].controller.static_compensation},
                      {"dynamic_compensation", specs[i].controller.dynamic_compensation},
                      {"ok", r.ok},
                      {"final_tip_z_m", Number(FinalValue(r.time, r.tip_z, kSettleWindow))},
                      {"simulated_s", r.simulated_s}};
    if (!r.ok) j["failure"] = r.failure;
    if (!r.csv.empty()) j["csv"] = r.csv;
    runs.push_back(j);
  }
  s["runs"] = runs;
  s["from"] = {specs[0].from.x_m, specs[0].from.x_k, specs[0].from.x_t};
  s["to"] = {specs[0].to.x_m, specs[0].to.x_k, specs[0].to.x_t};
  s["path_duration_s"] = specs[0].path_duration;
  s["deadband_transition"] = specs[0].controller.deadband[0].transition;
  s["payload_adaptation"] = specs.back().controller.payload_adaptation;

  auto final_z = [&](int i) { return FinalValue(report.runs[i].time, report.runs[i].tip_z, kSettleWindow); };
  if (o.name == "lab-path" || o.name == "sim-path") {
    const double unc = (final_z(1) - final_z(0)) * 1000.0, comp = (final_z(2) - final_z(0)) * 1000.0;
    s["static_deflection_mm"] = {{"uncompensated", Number(-unc)}, {"compensated", Number(-comp)}};
    s["reduction_pct"] = Number(100.0 * (1.0 - std::abs(comp) / std::abs(unc)));
    if (o.name == "lab-path") {
      s["paper"] = {{"static_deflection_mm", {{"uncompensated", 56.8}, {"compensated", 5.7}}}, {"reduction_pct", 90.0}};
    } else {
      s["paper"] = ordered_json::object();  // section 6 gives curves, not figures
    }
  }
  if (o.name == "sim-path" || o.name == "impulse") {
    const int off = o.name == "impulse" ? 0 : 1, on = o.name == "impulse" ? 1 : 2;
    const Impulse& imp = *specs[off].impulse;
    const auto f_off = FitDecay(report.runs[off].time, report.runs[off].tip_z, imp.time + imp.duration, final_z(off));
    const auto f_on = FitDecay(report.runs[on].time, report.runs[on].tip_z, imp.time + imp.duration, final_z(on));
    s["impulse"] = {{"time_s", imp.time}, {"duration_s", imp.duration}, {"force_n", imp.force}};
    s["damping_ratio"] = {{"off", Number(f_off.damping_ratio)}, {"on", Number(f_on.damping_ratio)}};
    s["settling_time_s"] = {{"off", Round(f_off.settling_time_s, 2)}, {"on", Round(f_on.settling_time_s, 2)},
                            {"band_mm", 2.0}};
    s["oscillation_rad_s"] = {{"off", Number(f_off.omega_d)}, {"on", Number(f_on.omega_d)}};
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s["simulated_s"] = simulated;
  s["wall_s"] = wall;
  s["realtime_factor"] = simulated / wall;
  s["ok"] = report.ok;
  if (!o.out_dir.empty()) {
    const std::string path = fmt::format("{}/{}_summary.json", o.out_dir, o.name);
    {
      std::ofstream f(path + ".tmp");
      f << s.dump(2) << "\n";
      if (!f) throw ModelError(fmt::format("{}: cannot write", path + ".tmp"));
    }
    if (std::rename((path + ".tmp").c_str(), path.c_str()) != 0) throw ModelError(fmt::format("{}: cannot write", path));
    s["summary_file"] = path;
  }
  return report;
}

}  // namespace crane::sim
