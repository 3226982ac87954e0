#include "studies/experiments.h"
#include "studies/self_calibration.h"
#include "studies/run_metrics.h"

#include "scenario/document.h"
#include "scenario/keys.h"
#include "scenario/scenario.h"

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

#include "core/parallel.h"
#include "controller/filter/tip_frequency.h"
#include "controller/kinematics/paper_paths.h"
#include "core/atomic_file.h"
#include "sim/analysis.h"
#include "sim/model.h"
#include "sim/model_source.h"
#include "sim/plant.h"
#include "studies/row_metrics.h"

#include <yaml-cpp/yaml.h>

namespace crane::studies {

using namespace crane::sim;  // the plant

namespace {

using nlohmann::ordered_json;

double Round(double v, int digits) {
  const double s = std::pow(10.0, digits);
  return std::round(v * s) / s;
}

ordered_json Number(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

std::vector<RunSpec> ExperimentRunsAsSpecified(const ExperimentOptions& o);

// The impulse experiment's first vertical mode: the plant's (linearized with the oil columns, at
// the pose, with the payload and the run's overrides), eq. 54's at the pose's x_t, and, with
// frequency identification on, the bandpass centre each run ended with. Errors against the plant's.
ordered_json FirstModeSummary(const std::string& model_path, const std::vector<RunSpec>& specs,
                              const std::vector<RunResult>& runs) {
  const RunSpec& spec = specs[0];
  auto model = LoadModel(model_path, spec.plugin_overrides);
  mjModel* m = model.get();
  auto data = MakeData(m);
  const CraneModel crane(m);
  ApplyModelOverrides(m, crane, spec.overrides);
  crane.SetPayload(m, data.get(), spec.payload_kg);
  const Mode mode = FirstVerticalMode(m, data.get(), crane, spec.from);
  const double eq54 = controller::EstimatedTipFrequency(spec.from.x_t);
  auto error_pct = [&](double w) { return Number(Round(100.0 * (w - mode.omega) / mode.omega, 2)); };
  ordered_json f = {{"flex_stiffness_n_m_per_rad", m->jnt_stiffness[m->dof_jntid[crane.flex_dof()]]},
                    {"plant_rad_s", Round(mode.omega, 4)},
                    {"plant_damping_ratio", Round(mode.damping_ratio, 4)},
                    {"eq54_rad_s", Round(eq54, 4)},
                    {"eq54_error_pct", error_pct(eq54)}};
  const bool identifying =
      std::any_of(specs.begin(), specs.end(), [](const RunSpec& r) { return r.controller.frequency_identification; });
  f["identification"] = identifying;
  if (identifying) {
    ordered_json w, e, n;
    const char* names[] = {"off", "on"};
    for (size_t i = 0; i < runs.size() && i < 2; ++i) {
      const double last = runs[i].omega_f.empty() ? NAN : runs[i].omega_f.back();
      w[names[i]] = Number(Round(last, 4));
      e[names[i]] = error_pct(last);
      n[names[i]] = runs[i].frequency_updates;
    }
    f["identified_rad_s"] = w;
    f["identified_error_pct"] = e;
    f["identified_updates"] = n;
  }
  return f;
}

// A scenario file's run (the last) against its references (ExperimentRunsAsSpecified's order):
// the batch row's metrics (studies/row_metrics.h), their nulls' reasons into `nulls`, and each
// loaded run's largest |dz| in the motion for the deflection plot.
void ScenarioMetrics(const std::vector<RunSpec>& specs, const std::vector<RunResult>& runs, ordered_json& s,
                     ordered_json& nulls) {
  const size_t n = specs.size();
  const Reference unloaded = ReferenceOf(runs[0], specs[0]);
  const std::optional<Reference> uncompensated =
      n == 3 ? std::optional<Reference>(ReferenceOf(runs[1], specs[1])) : std::nullopt;
  ordered_json row;
  FillRow(row, runs[n - 1], specs[n - 1], unloaded, uncompensated);
  for (const auto& [k, why] : row["null_reasons"].items()) nulls[k] = why;
  row.erase("null_reasons");
  const auto [from, to] = MotionWindow(specs[n - 1]);
  s["motion"] = {{"window_s", {from, to}}};
  s["runs"][n - 1]["motion_max_z_mm"] = row["motion_max_z_mm"];
  if (n == 3) {
    const MotionDeviation m =
        CompareMotion(Trace(runs[1], "run " + runs[1].name), Trace(runs[0], "run " + runs[0].name), from, to);
    s["runs"][1]["motion_max_z_mm"] = Number(m.max_z_mm);
  }
  s["metrics"] = row;
}

}  // namespace


const std::vector<std::string>& ExperimentNames() {
  static const std::vector<std::string> names{"lab-path", "sim-path", "impulse"};
  return names;
}

ExperimentOptions ScenarioExperiment(const std::string& file, const std::string& out_dir) {
  const scenario::Scenario sc = scenario::LoadScenario(file);
  ExperimentOptions o;
  o.name = sc.run.name;
  o.scenario_file = file;
  o.model_path = sc.model_path;
  o.weights_path = sc.Weights();
  o.calibration = sc.calibration;
  o.out_dir = out_dir;
  return o;
}

std::vector<RunSpec> ExperimentRuns(const ExperimentOptions& o) {
  auto runs = ExperimentRunsAsSpecified(o);
  for (auto& r : runs) {
    if (r.name.ends_with("-paper")) continue;  // the paper's configuration stays the paper's
    if (o.transition) r.controller.SetTransition(*o.transition);
    if (o.payload_adaptation)
      r.controller.payload_adaptation = r.controller.static_compensation && *o.payload_adaptation;
    if (o.frequency_identification) r.controller.frequency_identification = *o.frequency_identification;
  }
  return runs;
}

namespace {

// The experiment's runs from its scenario files (scenarios/NAME/RUN.yaml),
// with the command line's values assigned over the file's through the key
// table, so that they are validated like the file's.
std::vector<RunSpec> ExperimentRunsAsSpecified(const ExperimentOptions& o) {
  if (!o.scenario_file.empty()) {  // the references first, in the named experiments' order
    RunSpec run = scenario::LoadScenario(o.scenario_file).run;
    std::vector<RunSpec> specs{UnloadedReference(run)};
    // Named for what it is beside its references (its CSV NAME_compensated.csv); an unloaded run
    // without a compensator is its reference's twin and keeps the scenario's name.
    if (RunPartName(run) != specs[0].name) run.name = RunPartName(run);
    if (Compensated(run)) specs.push_back(UncompensatedReference(run));
    specs.push_back(run);
    return specs;
  }
  std::vector<std::string> runs;
  if (o.name == "lab-path" || o.name == "sim-path") {
    // Ours, then the same three in the paper's configuration (ControllerConfig::Paper).
    runs = {"unloaded", "uncompensated", "compensated", "unloaded-paper", "uncompensated-paper", "compensated-paper"};
  } else if (o.name == "impulse") {
    runs = {"uncompensated", "compensated"};  // the dynamic compensator off, on
  } else {
    throw InputError(fmt::format("unknown experiment '{}' (one of lab-path, sim-path, impulse)", o.name));
  }
  std::vector<RunSpec> specs;
  std::optional<double> mjcf_flex;  // the model's flexible joint stiffness [N m/rad], read once if needed
  for (const auto& run : runs) {
    const std::string file = fmt::format("{}/{}/{}.yaml", ScenarioDir(), o.name, run);
    scenario::Document doc;
    try {
      doc = scenario::ReadDocument(YAML::LoadFile(file), file);
    } catch (const YAML::Exception& e) {
      throw InputError(fmt::format("{}: cannot read the experiment's scenario: {}", file, e.what()));
    }
    // The command line's values, typed and checked by the key table as the file's are.
    auto option = [&](const char* name, const std::string& key, scenario::Value v) {
      try {
        doc.Set(scenario::Assign(key, std::move(v), {file, 1, name}));
      } catch (const scenario::ValueError& e) {
        throw InputError(fmt::format("{}: {}: {}", name, e.key(), e.reason()), e.key());
      }
    };
    auto triple = [](const kinematics::CylinderPositions& x) { return scenario::Triple{x.x_m, x.x_k, x.x_t}; };
    if (o.from) option("--from", "path.from", triple(*o.from));
    if (o.to) option("--to", "path.to", triple(*o.to));
    const auto* payload = doc.Find("payload");  // the runs without one keep theirs
    if (o.payload_kg && (payload ? std::get<double>(payload->value) : RunSpec{}.payload_kg) > 0.0) {
      option("--payload", "payload", *o.payload_kg);
    }
    if (o.duration_s) option("--duration", "duration", *o.duration_s);
    RunSpec spec;
    try {
      spec = scenario::Resolve(doc, std::filesystem::path(file).parent_path().string()).run;
    } catch (const scenario::ValueError& e) {
      if (e.where().label.empty()) throw;
      throw InputError(fmt::format("{}: {}: {}", e.where().label, e.key(), e.reason()), e.key());
    }
    if (o.flex_scale) {  // an ordinary override of the typed run (scenario/keys.h)
      double base = 0.0;
      if (spec.overrides.flex_stiffness) {
        base = *spec.overrides.flex_stiffness;
      } else {
        if (!mjcf_flex) {
          const auto m = LoadModel(o.model_path.empty() ? DefaultModelPath() : o.model_path);
          mjcf_flex = m->jnt_stiffness[m->dof_jntid[CraneModel(m.get()).flex_dof()]];
        }
        base = *mjcf_flex;
      }
      scenario::ApplyOverride(spec, "flex_stiffness", {*o.flex_scale * base});
    }
    specs.push_back(std::move(spec));
  }
  return specs;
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
  ModelCache models;  // the runs of one plant share its compiled model (an experiment's runs: one)
  models.Source(model);
  ordered_json calibration;
  if (needs_estimator && o.calibration.On()) {
    // The crane of the file's run (its overrides and transducers) calibrated on itself.
    scenario::Scenario own;
    own.run = specs.back();
    own.model_path = model;
    own.calibration = o.calibration;
    const auto m = models.Get(model, own.run.plugin_overrides);
    auto c =
        CalibrateInto(m.get(), own, CalibrationKey(own), o.out_dir.empty() ? "" : o.out_dir + "/calibrations", o.jobs);
    estimator = std::move(c.estimator);
    calibration = std::move(c.row);
  } else if (needs_estimator) {
    estimator = controller::DeflectionEstimator::Load(weights);
    const bool adapt =
        std::any_of(specs.begin(), specs.end(), [](const RunSpec& s) { return s.controller.payload_adaptation; });
    if (adapt && !estimator->payload_model()) {
      throw InputError(fmt::format(
          "{}: key 'payload_model': missing, payload adaptation needs it (or use --payload-adaptation off)", weights));
    }
  }

  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  }
  ExperimentReport report;
  report.runs.resize(specs.size());
  ParallelFor(static_cast<int>(specs.size()), o.jobs, [&](int i, int) {
    const std::string csv = o.out_dir.empty() ? "" : fmt::format("{}/{}_{}.csv", o.out_dir, o.name, specs[i].name);
    const auto m = models.Get(model, specs[i].plugin_overrides);
    report.runs[i] = RunLockstep(m.get(), specs[i], estimator ? &*estimator : nullptr, csv,
                                 i < static_cast<int>(observers.size()) ? observers[i] : StepObserver{});
  });

  ordered_json& s = report.summary;
  s["experiment"] = o.name;
  if (!o.scenario_file.empty()) s["scenario"] = o.scenario_file;
  s["model"] = model;
  if (!calibration.is_null()) {
    s["calibration"] = calibration;
  } else if (needs_estimator) {
    s["weights"] = weights;
  }
  double simulated = 0.0;
  ordered_json runs = ordered_json::array();
  for (size_t i = 0; i < specs.size(); ++i) {
    const auto& r = report.runs[i];
    report.ok = report.ok && r.verdict.ok();
    report.completed = report.completed && r.completed;
    simulated += r.simulated_s;
    ordered_json j = {{"name", r.name},
                      {"payload_kg", specs[i].payload_kg},
                      {"position_control", specs[i].controller.position_control},
                      {"static_compensation", specs[i].controller.static_compensation},
                      {"dynamic_compensation", specs[i].controller.dynamic_compensation},
                      {"payload_adaptation", specs[i].controller.payload_adaptation},
                      {"ok", r.verdict.ok()},
                      {"verdict", metrics::VerdictName(r.verdict.verdict)},
                      {"verdict_reason", r.verdict.reason},
                      {"final_tip_z_m", Number(FinalTipZ(r))},
                      {"final_tip_range_mm", Number(FinalTipRangeMm(r))},
                      {"simulated_s", r.simulated_s}};
    if (std::isfinite(r.verdict.amplitude)) {
      j["limit_cycle"] = {{"amplitude_mm", r.verdict.amplitude * 1e3}, {"period_s", r.verdict.period}};
    }
    if (!r.completed) j["failure"] = r.failure;
    if (!r.csv.empty()) j["csv"] = r.csv;
    runs.push_back(j);
  }
  s["runs"] = runs;
  s["from"] = {specs[0].from.x_m, specs[0].from.x_k, specs[0].from.x_t};
  s["to"] = {specs[0].to.x_m, specs[0].to.x_k, specs[0].to.x_t};
  s["path_duration_s"] = specs[0].path_duration;
  s["deadband_transition"] = specs[0].controller.deadband[0].transition;
  s["payload_adaptation"] = specs.back().controller.payload_adaptation;

  auto final_z = [&](int i) { return FinalTipZ(report.runs[i]); };
  ordered_json nulls = ordered_json::object();  // why a metric is null
  const bool named = o.scenario_file.empty();  // a scenario file may be called lab-path too
  if (named && (o.name == "lab-path" || o.name == "sim-path")) {
    // Between settled runs only (CompareStatic); the paper's configuration against its own references
    // (the same loops: the deadzone u~/k_p of proportional loops moves the unloaded tip too).
    auto judged = [&](int i) {
      return Judged{fmt::format("run {}", report.runs[i].name), final_z(i), report.runs[i].verdict};
    };
    const double band = specs[0].verdict.band;
    auto compare = [&](int unloaded, int payload, int compensated, const std::string& prefix) {
      const Judged u = judged(payload);
      const StaticComparison unc = CompareStatic(u, judged(unloaded), nullptr, band);
      const StaticComparison comp = CompareStatic(judged(compensated), judged(unloaded), &u, band);
      if (!unc.deflection_null.empty()) nulls[prefix + "static_deflection_mm.uncompensated"] = unc.deflection_null;
      if (!comp.deflection_null.empty()) nulls[prefix + "static_deflection_mm.compensated"] = comp.deflection_null;
      if (!comp.reduction_null.empty()) nulls[prefix + "reduction_pct"] = comp.reduction_null;
      return std::make_pair(
          ordered_json{{"uncompensated", Number(unc.deflection_mm)}, {"compensated", Number(comp.deflection_mm)}},
          Number(comp.reduction_pct));
    };
    const auto ours = compare(0, 1, 2, "");
    s["static_deflection_mm"] = ours.first;
    s["reduction_pct"] = ours.second;
    // During the motion, each loaded run against its own configuration's unloaded run.
    const auto [from, to] = MotionWindow(specs[0]);
    auto motion = [&](int unloaded, int run, const std::string& key) {
      const MotionDeviation m =
          CompareMotion(Trace(report.runs[run], "run " + report.runs[run].name),
                        Trace(report.runs[unloaded], "run " + report.runs[unloaded].name), from, to);
      if (!m.null.empty()) nulls[key] = m.null;
      s["runs"][run]["motion_max_z_mm"] = Number(m.max_z_mm);  // for the deflection plot
      return ordered_json{{"max_z_mm", Number(m.max_z_mm)}, {"rms_z_mm", Number(m.rms_z_mm)},
                          {"max_z_at_s", Number(m.max_z_at_s)}, {"signed_max_z_mm", Number(m.signed_max_z_mm)},
                          {"max_x_mm", Number(m.max_x_mm)}, {"rms_x_mm", Number(m.rms_x_mm)}};
    };
    s["motion"] = {{"window_s", {from, to}},
                   {"uncompensated", motion(0, 1, "motion.uncompensated")},
                   {"compensated", motion(0, 2, "motion.compensated")}};
    const auto paper = compare(3, 4, 5, "paper_configuration.");
    s["paper_configuration"] = {{"static_deflection_mm", paper.first}, {"reduction_pct", paper.second},
                                {"motion", {{"uncompensated", motion(3, 4, "paper_configuration.motion.uncompensated")},
                                            {"compensated", motion(3, 5, "paper_configuration.motion.compensated")}}}};
    if (o.name == "lab-path") {
      s["paper"] = {{"static_deflection_mm", {{"uncompensated", 56.8}, {"compensated", 5.7}}}, {"reduction_pct", 90.0}};
    } else {
      s["paper"] = ordered_json::object();  // section 6 gives curves, not figures
    }
  }
  if (named && (o.name == "sim-path" || o.name == "impulse")) {
    const int off = o.name == "impulse" ? 0 : 1, on = o.name == "impulse" ? 1 : 2;
    const Impulse& imp = specs[off].impulses.at(0);
    const auto f_off = ImpulseDecay(report.runs[off], specs[off]);
    const auto f_on = ImpulseDecay(report.runs[on], specs[on]);
    auto reason = [&](const char* key, const char* which, const std::string& why) {
      if (!why.empty()) nulls[fmt::format("{}.{}", key, which)] = why;
    };
    reason("damping_ratio", "off", f_off.damping_reason);
    reason("damping_ratio", "on", f_on.damping_reason);
    reason("settling_time_s", "off", f_off.settling_reason);
    reason("settling_time_s", "on", f_on.settling_reason);
    s["impulse"] = {{"time_s", imp.time}, {"duration_s", imp.duration}, {"force_n", imp.force}};
    s["damping_ratio"] = {{"off", Number(f_off.damping_ratio)},
                          {"on", Number(f_on.damping_ratio)},
                          {"method",
                           "the dominant of one or two damped modes with offset and drift fitted to the whole "
                           "decay (metrics/damping.h)"}};
    // The second mode, where the fit justifies one (a residual ringing beside the dominant decay).
    s["second_mode"] = {
        {"off",
         {{"damping_ratio", Number(f_off.second_damping_ratio)}, {"omega_d_rad_s", Number(f_off.second_omega_d)}}},
        {"on", {{"damping_ratio", Number(f_on.second_damping_ratio)}, {"omega_d_rad_s", Number(f_on.second_omega_d)}}}};
    s["settling_time_s"] = {{"off", Number(Round(f_off.settling_time_s, 2))},
                            {"on", Number(Round(f_on.settling_time_s, 2))},
                            {"band_mm", specs[off].verdict.band * 1e3}};
    s["oscillation_rad_s"] = {{"off", Number(f_off.omega_d)}, {"on", Number(f_on.omega_d)}};
  }
  if (!o.scenario_file.empty()) {
    ScenarioMetrics(specs, report.runs, s, nulls);
    report.ok = report.runs.back().verdict.ok();  // the references' verdicts decide only what is measured
  }
  s["null_reasons"] = nulls;
  if (o.name == "impulse" && o.scenario_file.empty()) s["first_mode"] = FirstModeSummary(model, specs, report.runs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  s["simulated_s"] = simulated;
  s["wall_s"] = wall;
  s["realtime_factor"] = simulated / wall;
  s["ok"] = report.ok;  // every run settled
  if (!o.out_dir.empty()) {
    const std::string path = fmt::format("{}/{}_summary.json", o.out_dir, o.name);
    io::WriteFileAtomically(path, s.dump(2) + "\n");
    s["summary_file"] = path;
  }
  return report;
}

}  // namespace crane::studies
