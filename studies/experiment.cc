#include "studies/experiment.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>

#include "core/atomic_file.h"
#include "sim/analysis.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"

namespace crane::studies {

using namespace crane::sim;  // the plant

namespace {

// The CSV's columns, one row per controller step. Units in the names.
constexpr const char* kHeader =
    "time_s,ref_main_m,ref_knuckle_m,ref_telescope_m,modref_main_m,modref_knuckle_m,modref_telescope_m,"
    "x_main_m,x_knuckle_m,x_telescope_m,tip_x_m,tip_z_m,p_a_main_pa,p_b_main_pa,p_a_knuckle_pa,p_b_knuckle_pa,"
    "p_a_telescope_pa,p_b_telescope_pa,u_ff_main,u_ff_knuckle,u_ff_telescope,u_fb_main,u_fb_knuckle,"
    "u_fb_telescope,u_comp,u_main,u_knuckle,u_telescope,payload_estimate_kg\n";

}  // namespace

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
  const Crane crane(m);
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
  csv.Write(kHeader);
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
    if (csv.get()) {
      csv.Print("{:.2f},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
                "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},"
                "{:.9g},{:.9g},{:.9g},{:.6g}\n",
                t, o.reference[0], o.reference[1], o.reference[2], o.modified_reference[0], o.modified_reference[1],
                o.modified_reference[2], state.position[0], state.position[1], state.position[2], tip.x, tip.z,
                state.p_a[0], state.p_b[0], state.p_a[1], state.p_b[1], state.p_a[2], state.p_b[2], o.u_ff[0],
                o.u_ff[1], o.u_ff[2], o.u_fb[0], o.u_fb[1], o.u_fb[2], o.u_comp, o.command.u[0], o.command.u[1],
                o.command.u[2], o.payload_kg);
    }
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

double FinalValue(const std::vector<double>& t, const std::vector<double>& z, double window) {
  if (t.empty()) return NAN;
  const double from = t.back() - window;
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= from - 1e-9) sum += z[i], ++n;
  return sum / n;
}

double FinalTipZ(const RunResult& r) { return r.completed ? FinalValue(r.time, r.tip_z, r.window) : NAN; }

double FinalTipRangeMm(const RunResult& r) {
  if (!r.completed || r.time.empty()) return NAN;
  const double from = r.time.back() - r.window;
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < r.time.size(); ++i) {
    if (r.time[i] >= from - 1e-9) lo = std::min(lo, r.tip_z[i]), hi = std::max(hi, r.tip_z[i]);
  }
  return (hi - lo) * 1000.0;
}

metrics::RunVerdict JudgeRun(const RunResult& r, const RunSpec& spec) {
  return metrics::Judge(r.time, {{"tip z", &r.tip_z}, {"tip x", &r.tip_x}}, QuietFrom(spec), spec.verdict);
}

double StaticDeflectionMm(double z_run, double z_unloaded) { return metrics::DeflectionMm(z_run, z_unloaded); }

StaticComparison CompareStatic(const Judged& run, const Judged& unloaded, const Judged* uncompensated, double band) {
  auto unsettled = [](const Judged& j) {
    return j.verdict.ok() ? std::string()
                          : fmt::format("{} is {}: {}", j.role, metrics::VerdictName(j.verdict.verdict), j.verdict.reason);
  };
  StaticComparison c;
  c.deflection_null = unsettled(run);
  if (c.deflection_null.empty()) c.deflection_null = unsettled(unloaded);
  if (c.deflection_null.empty()) c.deflection_mm = StaticDeflectionMm(run.final_z, unloaded.final_z);
  if (!uncompensated) return c;
  c.reduction_null = c.deflection_null.empty() ? unsettled(*uncompensated) : c.deflection_null;
  const double unc = StaticDeflectionMm(uncompensated->final_z, unloaded.final_z);
  if (c.reduction_null.empty() && !(std::abs(unc) > band * 1e3)) {
    c.reduction_null = fmt::format(
        "the uncompensated deflection {:.3f} mm is within the verdict band (+-{:.2f} mm): no reduction to measure", unc,
        band * 1e3);
  }
  if (c.reduction_null.empty()) c.reduction_pct = ReductionPct(c.deflection_mm, unc);
  return c;
}

std::pair<double, double> MotionWindow(const RunSpec& run) { return {run.verdict.motion_from, scenario::PathEnd(run)}; }

TipTrace Trace(const RunResult& r, std::string role) { return {&r.time, &r.tip_x, &r.tip_z, std::move(role)}; }

MotionDeviation CompareMotion(const TipTrace& run, const TipTrace& unloaded, double from, double to) {
  MotionDeviation m;
  auto none = [&]() {  // every figure null, the window kept
    m = MotionDeviation{};
    m.from = from;
    m.to = to;
  };
  none();
  if (!(to > from)) {
    m.null = fmt::format("no motion after verdict.motion_from {:.2f} s: the path ends at {:.2f} s", from, to);
    return m;
  }
  for (const TipTrace* t : {&run, &unloaded}) {
    const auto& time = *t->time;
    if (time.empty() || time.back() < to - 1e-9) {
      m.null = fmt::format("{} ended at {:.2f} s, before the motion's end {:.2f} s", t->role,
                           time.empty() ? 0.0 : time.back(), to);
      return m;
    }
  }
  const auto &t = *run.time, &tu = *unloaded.time;
  double sz = 0.0, sx = 0.0;
  long n = 0;
  m.max_z_mm = m.max_x_mm = 0.0;
  for (size_t i = 0; i < t.size() && i < tu.size(); ++i) {
    if (t[i] < from - 1e-9 || t[i] > to + 1e-9) continue;
    if (std::abs(t[i] - tu[i]) > 1e-9) {
      none();
      m.null = fmt::format("the runs' samples differ at {:.4f} s / {:.4f} s: not on one grid", t[i], tu[i]);
      return m;
    }
    const double dz = ((*run.tip_z)[i] - (*unloaded.tip_z)[i]) * 1e3, dx = ((*run.tip_x)[i] - (*unloaded.tip_x)[i]) * 1e3;
    if (std::abs(dz) > m.max_z_mm) m.max_z_mm = std::abs(dz), m.max_z_at_s = t[i], m.signed_max_z_mm = dz;
    m.max_x_mm = std::max(m.max_x_mm, std::abs(dx));
    sz += dz * dz, sx += dx * dx, ++n;
  }
  if (n == 0) {
    none();
    m.null = fmt::format("no sample in [{:.2f}, {:.2f}] s", from, to);
    return m;
  }
  m.rms_z_mm = std::sqrt(sz / n);
  m.rms_x_mm = std::sqrt(sx / n);
  return m;
}

double ReductionPct(double deflection_mm, double uncompensated_mm) {
  return 100.0 * (1.0 - std::abs(deflection_mm) / std::abs(uncompensated_mm));
}

bool Compensated(const RunSpec& run) { return run.controller.static_compensation || run.controller.dynamic_compensation; }

RunSpec UncompensatedReference(const RunSpec& run) {
  RunSpec r = run;
  r.name = run.name + "-uncompensated";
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
  return r;
}

RunSpec UnloadedReference(const RunSpec& run) {
  RunSpec r = UncompensatedReference(run);
  r.name = run.name + "-unloaded";
  r.payload_kg = 0.0;
  // No payload, nothing for a load impulse to push: 4000 N on the empty hook rings the tip by far
  // more than the loaded crane, and the reference is for the static deflection alone.
  r.impulses.clear();
  return r;
}

DecayFit FitDecay(const std::vector<double>& t, const std::vector<double>& z, double from, double to, double z_final,
                  double band, double window) {
  DecayFit f;
  std::vector<double> tt, zz;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] < to) tt.push_back(t[i]), zz.push_back(z[i]);
  const metrics::DampingFit fit = metrics::FitDampedMode(tt, zz, from);
  f.damping_ratio = fit.damping_ratio;
  f.damping_reason = fit.reason;
  f.zeta_lower_bound = fit.determined() ? fit.damping_ratio : fit.aperiodic ? metrics::DampingFitOptions{}.max_zeta : NAN;
  if (fit.has_second) f.second_damping_ratio = fit.second.damping_ratio, f.second_omega_d = fit.second.omega_d;
  // The frequency the fit found, when it found a mode (even one too poorly determined for zeta).
  if (fit.explained >= metrics::DampingFitOptions{}.min_explained) f.omega_d = fit.omega_d;
  if (t.empty() || !std::isfinite(z_final)) {
    f.settling_reason = "the run has no final value";
    return f;
  }
  double last_out = from;
  for (size_t i = 0; i < tt.size(); ++i)
    if (tt[i] >= from && std::abs(zz[i] - z_final) > band) last_out = tt[i];
  const double end = tt.empty() ? from : tt.back();
  if (last_out > end - window) {
    f.settling_reason = fmt::format("still outside +-{:.2f} mm at t = {:.2f} s, within the last {:.2f} s before {:.2f} s",
                                    band * 1e3, last_out, window, end);
  } else {
    f.settling_time_s = last_out - from;
  }
  return f;
}

DecayFit ImpulseDecay(const RunResult& r, const RunSpec& spec) {
  DecayFit none;
  if (spec.impulses.empty()) {
    none.damping_reason = none.settling_reason = "no impulse";
    return none;
  }
  if (!r.completed) {
    none.damping_reason = none.settling_reason = "the run did not complete";
    return none;
  }
  const double from = spec.impulses[0].time + spec.impulses[0].duration;
  const double to = spec.impulses.size() < 2 ? INFINITY : spec.impulses[1].time;
  return FitDecay(r.time, r.tip_z, from, to, FinalTipZ(r), spec.verdict.band, spec.verdict.window);
}

}  // namespace crane::studies
