// crane experiment NAME: the paper's experiments on the simulated crane, the
// controller in lockstep at 100 Hz; CSVs and a summary beside the paper's figures.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <filesystem>

#include "apps/cli.h"
#include "controller/estimator/estimator.h"
#include "renders/gl_context.h"
#include "renders/plots.h"
#include "scenario/scenario.h"
#include "studies/experiments.h"
#include "studies/run_metrics.h"
#include "studies/spec.h"
#include "controller/paper_parameters.h"

namespace crane::apps {

namespace {

// The overrides' ranges, for the help and the checks alike (the scenario's, docs/scenario.md).
constexpr double kMaxPayload = 5000.0;   // [kg]
constexpr double kMaxTransition = 0.1;   // [-]
constexpr double kMaxFlexScale = 10.0;   // [-]

kinematics::CylinderPositions Point(const std::string& option, const std::string& text) {
  const auto v = ParseList(option, text, 3);
  const kinematics::CylinderPositions x{v[0], v[1], v[2]};
  const std::string bad = kinematics::CheckStroke(controller::NominalGeometry(), x);
  if (!bad.empty()) throw InputError(fmt::format("{} {}: {}", option, text, bad));
  return x;
}

std::string Mm(const nlohmann::ordered_json& v) {
  return v.is_number() ? fmt::format("{:8.2f}", v.get<double>()) : std::string("       -");
}

// A scenario run's metrics (a batch row's, studies/row_metrics.h): each number, "-" for a null
// (its reason under "not determined").
void PrintScenarioMetrics(const nlohmann::ordered_json& s) {
  const auto& m = s["metrics"];
  fmt::print("\n  run {} against its reference runs (docs/scenario.md, \"Sweeps\", for each metric)\n",
             s["runs"].back()["name"].get<std::string>());
  for (const auto& key : studies::RowMetrics()) {
    if (!m.contains(key)) continue;
    const auto& v = m[key];
    fmt::print("    {:28} {}\n", key, v.is_number() ? fmt::format("{:.6g}", v.get<double>()) : std::string("-"));
  }
}

}  // namespace

void PrintExperimentTable(const nlohmann::ordered_json& s) {
  const std::string what = s.contains("scenario") ? "scenario " + s["scenario"].get<std::string>()
                                                  : "experiment " + s["experiment"].get<std::string>();
  fmt::print("{}: {} -> {}, path {:.1f} s\n", what, s["from"].dump(), s["to"].dump(),
             s["path_duration_s"].get<double>());
  size_t width = 13;  // the longest run name: uncompensated (-paper)
  for (const auto& r : s["runs"]) width = std::max(width, r["name"].get<std::string>().size());
  for (const auto& r : s["runs"]) {
    fmt::print("  run {:{}} payload {:5.0f} kg  position {:3}  static {:3}  dynamic {:3}  adaptation {:3}  {}\n",
               r["name"].get<std::string>(), width, r["payload_kg"].get<double>(), r["position_control"] ? "on" : "off",
               r["static_compensation"] ? "on" : "off", r["dynamic_compensation"] ? "on" : "off",
               r.value("payload_adaptation", false) ? "on" : "off", r["verdict"].get<std::string>());
    fmt::print("      {}\n", r["verdict_reason"].get<std::string>());
  }
  if (s.contains("static_deflection_mm")) {
    const auto& d = s["static_deflection_mm"];
    const auto& p = s["paper"];
    const bool paper = p.contains("static_deflection_mm");
    const auto& pc = s["paper_configuration"];
    fmt::print(
        "\n  static deflection at the path's end   model [mm]   model, the paper's configuration [mm]   paper [mm]\n");
    fmt::print("    uncompensated                       {}   {}                            {}\n",
               Mm(d["uncompensated"]), Mm(pc["static_deflection_mm"]["uncompensated"]),
               paper ? Mm(p["static_deflection_mm"]["uncompensated"]) : Mm(nullptr));
    fmt::print("    compensated                         {}   {}                            {}\n", Mm(d["compensated"]),
               Mm(pc["static_deflection_mm"]["compensated"]),
               paper ? Mm(p["static_deflection_mm"]["compensated"]) : Mm(nullptr));
    fmt::print("    reduction [%]                       {}   {}                            {}\n",
               Mm(s["reduction_pct"]), Mm(pc["reduction_pct"]), paper ? Mm(p["reduction_pct"]) : Mm(nullptr));
  }
  if (s.contains("metrics")) PrintScenarioMetrics(s);
  if (s.contains("motion") && s["motion"].contains("compensated")) {
    const auto& m = s["motion"];
    const auto& pm = s["paper_configuration"]["motion"];
    fmt::print(
        "\n  during the motion ({:.1f}-{:.1f} s), tip against the unloaded run   model [mm]   model, the paper's "
        "configuration [mm]\n",
        m["window_s"][0].get<double>(), m["window_s"][1].get<double>());
    for (const char* run : {"uncompensated", "compensated"}) {
      fmt::print("    {:13} max |dz| {}   RMS dz {}   max |dx| {}   |  {}  {}  {}\n", run, Mm(m[run]["max_z_mm"]),
                 Mm(m[run]["rms_z_mm"]), Mm(m[run]["max_x_mm"]), Mm(pm[run]["max_z_mm"]), Mm(pm[run]["rms_z_mm"]),
                 Mm(pm[run]["max_x_mm"]));
    }
  }
  if (s.contains("damping_ratio")) {
    fmt::print("\n  after the load impulse                 off        on\n");
    auto z = [](const nlohmann::ordered_json& v) {
      return v.is_number() ? fmt::format("{:8.3f}", v.get<double>()) : std::string("       -");
    };
    fmt::print("    damping ratio                     {}  {}\n", z(s["damping_ratio"]["off"]),
               z(s["damping_ratio"]["on"]));
    fmt::print("    oscillation [rad/s]               {}  {}\n", z(s["oscillation_rad_s"]["off"]),
               z(s["oscillation_rad_s"]["on"]));
    fmt::print("    settling time to {:.0f} mm [s]         {}  {}\n", s["settling_time_s"]["band_mm"].get<double>(),
               Mm(s["settling_time_s"]["off"]), Mm(s["settling_time_s"]["on"]));
  }
  if (s.contains("first_mode")) {
    const auto& f = s["first_mode"];
    auto w = [](const nlohmann::ordered_json& v) {
      return v.is_number() ? fmt::format("{:8.3f}", v.get<double>()) : std::string("       -");
    };
    fmt::print("\n  first vertical mode [rad/s] (flex stiffness {:.4g} N m/rad)\n",
               f["flex_stiffness_n_m_per_rad"].get<double>());
    fmt::print("    plant (linearized)                {}\n", w(f["plant_rad_s"]));
    fmt::print("    eq. 54                            {}  ({:+.1f}%)\n", w(f["eq54_rad_s"]),
               f["eq54_error_pct"].get<double>());
    if (f.contains("identified_rad_s")) {
      fmt::print("    identified, run off / on          {}  {}  ({:+.1f}% / {:+.1f}%)\n",
                 w(f["identified_rad_s"]["off"]), w(f["identified_rad_s"]["on"]),
                 f["identified_error_pct"]["off"].get<double>(), f["identified_error_pct"]["on"].get<double>());
    }
  }
  if (s.contains("null_reasons") && !s["null_reasons"].empty()) {
    fmt::print("\n  not determined:\n");
    for (const auto& [k, why] : s["null_reasons"].items()) fmt::print("    {}: {}\n", k, why.get<std::string>());
  }
  fmt::print("\n  {:.0f} s simulated in {:.2f} s of wall time ({:.0f}x real time)\n", s["simulated_s"].get<double>(),
             s["wall_s"].get<double>(), s["realtime_factor"].get<double>());
  for (const auto& r : s["runs"])
    if (r.contains("csv")) fmt::print("  wrote {}\n", r["csv"].get<std::string>());
  if (s.contains("summary_file")) fmt::print("  wrote {}\n", s["summary_file"].get<std::string>());
}

void AddExperimentArgs(CLI::App& sub, ExperimentArgs& a) {
  auto* o = &a;
  // A scenario file where a name is expected: say which subcommand runs it (before the choices' check).
  const CLI::Validator scenario_file(
      [](std::string& v) -> std::string {
        if (!v.ends_with(".yaml") && !v.ends_with(".yml")) return "";
        return fmt::format("{} is a scenario file: `crane run {}` runs it (add --render for the video)", v, v);
      },
      "");
  sub.add_option("name", o->name, "lab-path (section 7), sim-path (section 6), impulse (Figure 29)")
      ->required()
      ->check(scenario_file)
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            const auto& names = studies::ExperimentNames();
            if (std::find(names.begin(), names.end(), v) != names.end()) return "";
            return fmt::format("'{}' is not an experiment ({}){}", v, fmt::join(names, ", "), Nearest(v, names));
          },
          fmt::format("{{{}}}", fmt::join(studies::ExperimentNames(), ","))));
  sub.add_option("--from", o->from, "Path start X_M,X_K,X_T [m] (impulse: the pose)");
  sub.add_option("--to", o->to, "Path end X_M,X_K,X_T [m]");
  sub.add_option("--payload", o->payload,
                 fmt::format("Payload [kg] (range [0, {}]) (default: the scenario's, {:g})", kMaxPayload,
                             controller::kNominalPayloadKg));
  sub.add_option(
      "--duration", o->duration,
      fmt::format("Simulated time of each run [s] (range (0, {}]) (default: the scenario's, the path's end + 20)",
                  scenario::kMaxDuration));
  sub.add_option(
      "--transition", o->transition,
      fmt::format("Eq. 66's transition region [-] (range (0, {}]) (default: 0.01, the paper's; the runs in the "
                  "paper's configuration keep it)",
                  kMaxTransition));
  sub.add_option("--payload-adaptation", o->payload_adaptation,
                 "on (default): scale the static compensation by the payload estimated from the load pressure while "
                 "the crane is quiet; off: the paper's compensator (the runs in the paper's configuration keep it off)")
      ->check(CLI::IsMember({"on", "off"}));
  sub.add_option(
      "--flex-scale", o->flex_scale,
      fmt::format("Scale the flexible joint's stiffness (the scenario's, else the MJCF's) by this factor [-]: a "
                  "plant eq. 54 does not describe (range (0, {}]) (default: 1)",
                  kMaxFlexScale));
  sub.add_option("--identify", o->identify,
                 "on: the bandpass centre identified online from the load pressure (not in the paper); off "
                 "(default): eq. 54")
      ->check(CLI::IsMember({"on", "off"}));
  sub.add_option("--model", o->model, "MJCF file of the crane (default: the shipped one)");
  sub.add_option("--weights", o->weights, "Estimator weights (default: " + scenario::DefaultWeightsPath() + ")");
  sub.add_option("--out", o->out, "Output folder for the CSVs, summary (and video, plots) (default: out/NAME)");
  sub.add_option("--jobs", o->jobs, "Runs in parallel (default: one per core)")->check(CLI::NonNegativeNumber);
}

studies::ExperimentOptions ExperimentOptionsFrom(const ExperimentArgs& a) {
    const auto* o = &a;
    studies::ExperimentOptions e;
    e.name = o->name;
    if (!o->from.empty()) e.from = Point("--from", o->from);
    if (!o->to.empty()) e.to = Point("--to", o->to);
    if (!std::isnan(o->payload)) {
      if (!(o->payload >= 0.0 && o->payload <= kMaxPayload)) {
        throw InputError(fmt::format("--payload {}: must be in [0, {}] kg", o->payload, kMaxPayload));
      }
      e.payload_kg = o->payload;
    }
    if (!std::isnan(o->duration)) {
      if (!(o->duration > 0.0) || o->duration > scenario::kMaxDuration) {
        throw InputError(fmt::format("--duration {}: must be in (0, {}] s", o->duration, scenario::kMaxDuration));
      }
      e.duration_s = o->duration;
    }
    if (!std::isnan(o->transition)) {
      if (!(o->transition > 0.0 && o->transition <= kMaxTransition)) {
        throw InputError(fmt::format("--transition {}: must be in (0, {}]", o->transition, kMaxTransition));
      }
      e.transition = o->transition;
    }
    if (!o->payload_adaptation.empty()) e.payload_adaptation = o->payload_adaptation == "on";
    if (!std::isnan(o->flex_scale)) {
      if (!(o->flex_scale > 0.0 && o->flex_scale <= kMaxFlexScale)) {
        throw InputError(fmt::format("--flex-scale {}: must be in (0, {}]", o->flex_scale, kMaxFlexScale));
      }
      e.flex_scale = o->flex_scale;
    }
    if (!o->identify.empty()) e.frequency_identification = o->identify == "on";
    e.model_path = o->model;
    e.weights_path = o->weights;
    e.out_dir = o->out.empty() ? "out/" + o->name : o->out;
    e.jobs = o->jobs;
    return e;
}

int RunAndReport(const studies::ExperimentOptions& e, bool json, const std::string& program) {
  const studies::ExperimentReport r = studies::RunExperiment(e);
  // The deflection against time in mm (gnuplot; without it, said and
  // skipped: the experiment's results are its CSVs and summary).
  std::string plot;
  if (r.completed && !e.out_dir.empty()) {  // a run that did not settle is the one to look at
    if (!renders::GnuplotAvailable()) {
      fmt::print(stderr, "{}: gnuplot is not installed: no deflection plot (apt-get install gnuplot-nox)\n", program);
    } else {
      try {
        plot = renders::WriteDeflectionPlot(e.name, renders::PlotRunsOf(r.summary), e.out_dir,
                                            renders::MotionWindowOf(r.summary));
      } catch (const renders::RenderError& err) {  // the CSVs are written: a plot that fails is reported
        fmt::print(stderr, "{}: no deflection plot: {}\n", program, err.what());
      }
    }
  }
  if (json) {
    auto s = r.summary;
    if (!plot.empty()) s["plots"] = {plot};
    fmt::print("{}\n", s.dump(2));
  } else {
    PrintExperimentTable(r.summary);
    if (!plot.empty()) fmt::print("  wrote {}\n", plot);
  }
  return r.ok ? 0 : 1;
}

Action AddExperiment(CLI::App& sub) {
  auto o = std::make_shared<ExperimentArgs>();
  AddExperimentArgs(sub, *o);
  auto json = std::make_shared<bool>(false);
  sub.add_flag("--json", *json, "Print the summary as JSON");
  return [o, json]() -> int { return RunAndReport(ExperimentOptionsFrom(*o), *json, "crane experiment"); };
}

}  // namespace crane::apps
