#include "studies/lockstep.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.h"
#include "sim/analysis.h"
#include "studies/run_metrics.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"

namespace crane::studies {

using namespace crane::sim;  // the plant

namespace {

// One CSV row into one buffer (no allocation per value).
void PrintRow(io::AtomicFile& csv, const std::vector<TraceColumn>& columns, const std::vector<double>& row) {
  fmt::memory_buffer b;
  for (size_t i = 0; i < row.size(); ++i) {
    if (i) b.push_back(',');
    if (columns[i].fixed) {
      fmt::format_to(std::back_inserter(b), "{:.{}f}", row[i], columns[i].digits);
    } else {
      fmt::format_to(std::back_inserter(b), "{:.{}g}", row[i], columns[i].digits);
    }
  }
  b.push_back('\n');
  csv.Write(std::string_view(b.data(), b.size()));
}

}  // namespace

const std::vector<TraceColumn>& TraceColumns() {
  // 9 significant digits; the time on its 10 ms grid; the payload estimate's kg and the valves'
  // learned widening to 6.
  static const std::vector<TraceColumn> columns{
      {"time_s", 2, true},        {"ref_main_m", 9},         {"ref_knuckle_m", 9},      {"ref_telescope_m", 9},
      {"modref_main_m", 9},        {"modref_knuckle_m", 9},   {"modref_telescope_m", 9}, {"x_main_m", 9},
      {"x_knuckle_m", 9},          {"x_telescope_m", 9},      {"tip_x_m", 9},            {"tip_z_m", 9},
      {"p_a_main_pa", 9},          {"p_b_main_pa", 9},        {"p_a_knuckle_pa", 9},     {"p_b_knuckle_pa", 9},
      {"p_a_telescope_pa", 9},     {"p_b_telescope_pa", 9},   {"u_ff_main", 9},          {"u_ff_knuckle", 9},
      {"u_ff_telescope", 9},       {"u_fb_main", 9},          {"u_fb_knuckle", 9},       {"u_fb_telescope", 9},
      {"u_comp", 9},               {"u_main", 9},             {"u_knuckle", 9},          {"u_telescope", 9},
      {"payload_estimate_kg", 6}, {"edge_scale", 6}};
  return columns;
}

const std::vector<double>& Column(const RunResult& r, std::string_view name) {
  const auto& columns = TraceColumns();
  for (size_t i = 0; i < columns.size() && i < r.columns.size(); ++i) {
    if (name == columns[i].name) return r.columns[i];
  }
  throw std::out_of_range(fmt::format("the run's trace has no column '{}'", name));
}

RunResult RunLockstep(const std::string& model_path, const RunSpec& spec,
                      const controller::DeflectionEstimator* estimator, const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer) {
  auto model = LoadModel(model_path, spec.plugin_overrides);
  return RunLockstep(model.get(), spec, estimator, csv_path, observer);
}

RunResult RunLockstep(const mjModel* base, const RunSpec& spec, const controller::DeflectionEstimator* estimator,
                      const std::string& csv_path,
                      const std::function<void(const mjModel*, const mjData*)>& observer,
                      const ControllerHook& after_step) {
  ModelPtr model(mj_copyModel(nullptr, base));
  if (!model) throw InputError("cannot copy the model");
  mjModel* m = model.get();
  auto data = MakeData(m);
  mjData* d = data.get();
  const CraneModel crane(m);
  const double unloaded_tip_z = PreparePlant(m, d, crane, spec);

  controller::DeflectionController ctrl(spec.controller, estimator);  // on its nominal crane, not the plant's
  SimulatedCrane io(m, d, crane, spec);  // impulses and sensors as the spec asks
  if (observer) io.SetObserver(observer);

  RunResult r;
  r.name = spec.name;
  r.csv = csv_path;
  r.unloaded_tip_z = unloaded_tip_z;
  io::AtomicFile csv(csv_path);  // a failed run leaves no CSV
  csv.OpenOrThrow();
  const auto& columns = TraceColumns();
  {
    std::string header;
    for (const auto& c : columns) header += (header.empty() ? "" : ",") + std::string(c.name);
    csv.Write(header + "\n");
  }
  r.columns.resize(columns.size());
  std::vector<double> row(columns.size());
  const double ts = controller::kControlPeriod;
  const long ticks = std::lround(spec.duration / ts);
  controller::CraneState state;
  io.Configure(0.0);
  io.Activate(0.0);
  for (long k = 0; k <= ticks; ++k) {
    const double t = k * ts;  // exact 100 Hz grid of simulated time
    if (io.Read(t, ts, state) != controller::IoStatus::kOk) {
      r.completed = false;
      r.failure = io.fault();
      break;
    }
    // The path begins where the crane is (as on the real crane, crane deploy).
    if (k == 0) ctrl.SetPath(scenario::PathFromMeasured(spec, state.position));
    const auto& o = ctrl.Step(state);
    if (io.Write(t, ts, o.command) != controller::IoStatus::kOk) {
      r.completed = false;
      r.failure = io.fault();
      break;
    }
    if (after_step) after_step(t, o, ctrl);
    const auto tip = io.TrackerTip();
    r.time.push_back(t);
    r.tip_x.push_back(tip.x);
    r.tip_z.push_back(tip.z);
    r.u_comp.push_back(o.u_comp);
    r.omega_f.push_back(o.omega_f);
    r.frequency_updates = o.frequency_updates;
    r.stiffness_scale = o.stiffness_scale;
    r.stiffness_ratio = ctrl.stiffness().ratio();
    row = {t,
           o.reference[0], o.reference[1], o.reference[2],
           o.modified_reference[0], o.modified_reference[1], o.modified_reference[2],
           state.position[0], state.position[1], state.position[2],
           tip.x, tip.z,
           state.p_a[0], state.p_b[0], state.p_a[1], state.p_b[1], state.p_a[2], state.p_b[2],
           o.u_ff[0], o.u_ff[1], o.u_ff[2],
           o.u_fb[0], o.u_fb[1], o.u_fb[2],
           o.u_comp,
           o.command.u[0], o.command.u[1], o.command.u[2],
           o.payload_kg,
           o.edge_scale};
    for (size_t i = 0; i < row.size(); ++i) r.columns[i].push_back(row[i]);
    if (csv.get()) PrintRow(csv, columns, row);
  }
  r.simulated_s = std::round(d->time * 1e6) / 1e6;  // the sum of 1 ms steps, to the microsecond
  r.window = spec.verdict.window;
  // The simulated crane's failures are the plant's (a MuJoCo warning, a non-finite reading, a
  // cylinder past its stop): it diverged.
  r.verdict = r.completed ? JudgeRun(r, spec) : metrics::Failed(metrics::Verdict::kDiverged, r.failure);
  if (r.completed && csv.get()) {
    csv.CommitOrThrow();
  }
  return r;
}

namespace {

std::string PaperSuffixed(const char* part, const std::string& name) {
  return std::string(part) + (name.ends_with("-paper") ? "-paper" : "");
}

}  // namespace

std::string RunPartName(const RunSpec& run) {
  const char* part = run.payload_kg == 0.0 ? "unloaded" : Compensated(run) ? "compensated" : "uncompensated";
  return PaperSuffixed(part, run.name);
}

bool Compensated(const RunSpec& run) {
  return run.controller.static_compensation || run.controller.dynamic_compensation;
}

RunSpec UncompensatedReference(const RunSpec& run) {
  RunSpec r = run;
  r.name = PaperSuffixed("uncompensated", run.name);
  auto& c = r.controller;
  c.static_compensation = c.dynamic_compensation = c.payload_adaptation = false;
  // What only the compensators read takes its default, so that cases differing only there share
  // their references.
  const controller::ControllerConfig defaults;
  c.k_pl = defaults.k_pl;
  c.u_comp_limit = defaults.u_comp_limit;
  c.reference_change_limit = defaults.reference_change_limit;
  c.payload_filter_s = defaults.payload_filter_s;
  c.payload_quiet_band = defaults.payload_quiet_band;
  c.payload_rate = defaults.payload_rate;
  c.frequency_identification = defaults.frequency_identification;
  c.identification = defaults.identification;
  c.static_fade_in_s = defaults.static_fade_in_s;
  c.inverse = defaults.inverse;
  c.dynamic_pressure_model = defaults.dynamic_pressure_model;
  c.dynamic_acceleration_model = defaults.dynamic_acceleration_model;
  c.stiffness = defaults.stiffness;  // no excitation pulse in the references
  return r;
}

RunSpec UnloadedReference(const RunSpec& run) {
  RunSpec r = UncompensatedReference(run);
  r.name = PaperSuffixed("unloaded", run.name);
  r.payload_kg = 0.0;
  // No payload, nothing for a load impulse to push: 4000 N on the empty hook rings the tip by far
  // more than the loaded crane, and the reference is for the static deflection alone.
  r.impulses.clear();
  return r;
}

}  // namespace crane::studies
