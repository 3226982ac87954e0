#include "studies/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace crane::studies {

double FinalTipZ(const RunResult& r) { return r.completed ? metrics::FinalValue(r.time, r.tip_z, r.window) : NAN; }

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
  return metrics::Judge(r.time, {{"tip z", &r.tip_z}, {"tip x", &r.tip_x}}, QuietFrom(spec),
                        {spec.verdict.band, spec.verdict.window});
}

double StaticDeflectionMm(double z_run, double z_unloaded) { return metrics::DeflectionMm(z_run, z_unloaded); }

StaticComparison CompareStatic(const Judged& run, const Judged& unloaded, const Judged* uncompensated, double band) {
  auto unsettled = [](const Judged& j) {
    return j.verdict.ok()
               ? std::string()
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
    const double dz = ((*run.tip_z)[i] - (*unloaded.tip_z)[i]) * 1e3,
                 dx = ((*run.tip_x)[i] - (*unloaded.tip_x)[i]) * 1e3;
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

DecayFit FitDecay(const std::vector<double>& t, const std::vector<double>& z, double from, double to, double z_final,
                  double band, double window) {
  DecayFit f;
  std::vector<double> tt, zz;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] < to) tt.push_back(t[i]), zz.push_back(z[i]);
  const metrics::DampingFit fit = metrics::FitDampedMode(tt, zz, from);
  f.damping_ratio = fit.damping_ratio;
  f.damping_reason = fit.reason;
  f.zeta_lower_bound = fit.determined() ? fit.damping_ratio
                       : fit.aperiodic  ? metrics::DampingFitOptions{}.max_zeta
                                        : NAN;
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
    f.settling_reason =
        fmt::format("still outside +-{:.2f} mm at t = {:.2f} s, within the last {:.2f} s before {:.2f} s", band * 1e3,
                    last_out, window, end);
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
