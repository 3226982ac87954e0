#include "studies/adaptation_loop.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "controller/filter/tip_frequency.h"

namespace crane::studies {

double TotalVariation(const std::vector<double>& h) {
  double tv = 0.0, previous = 0.0;
  for (double v : h) tv += std::abs(v - previous), previous = v;
  return tv;
}

AdaptationLoopReport AnalyseAdaptationLoop(const mjModel* model, const RunSpec& spec,
                                           const controller::DeflectionEstimator& estimator,
                                           const AdaptationLoopOptions& o) {
  const auto& c = spec.controller;
  if (!c.static_compensation || !c.payload_adaptation || !estimator.payload_model()) {
    throw std::invalid_argument(
        "the payload adaptation's loop needs static compensation and payload adaptation on, and an estimator "
        "with a payload model");
  }
  if (!(o.step != 0.0 && o.settle_s > 2.0 && o.record_s > 2.0 && o.check_s > 10.0)) {
    throw std::invalid_argument("adaptation loop: a step != 0, settle > 2 s, record > 2 s and check > 10 s");
  }
  // At rest at the path's end from the start, no impulse: the loop as it closes.
  RunSpec rest = spec;
  rest.from = rest.to = spec.to;
  rest.path_duration = 0.0;
  rest.impulses.clear();
  AdaptationLoopReport rep;
  rep.pose = spec.to;
  rep.payload_kg = spec.payload_kg;
  const double ts = controller::kControlPeriod, open_at = o.settle_s - 1.0, step_at = o.settle_s;

  // 1. The open loop's step response: the loop's own dynamics, so without the transducers' noise
  // and quantization (a disturbance, not part of the loop; its total variation would swamp the
  // bound), less a run held without the step (whatever the crane still does at rest).
  RunSpec quiet = rest;
  quiet.duration = o.settle_s + o.record_s;
  quiet.sensors.position_noise = quiet.sensors.pressure_noise = 0.0;
  quiet.sensors.position_resolution = quiet.sensors.pressure_resolution = 0.0;
  auto open_loop = [&](double step) {
    std::vector<double> target;
    bool held = false;
    const RunResult r = RunLockstep(model, quiet, &estimator, "", {},
                [&](double t, const controller::ControllerOutput& out, controller::DeflectionController& ctrl) {
                  if (t >= open_at - 0.5 * ts && !held) rep.settled_scale = out.payload_scale, held = true;
                  if (held) ctrl.HoldPayloadScale(rep.settled_scale + (t >= step_at - 0.5 * ts ? step : 0.0));
                  if (t >= open_at - 0.5 * ts) target.push_back(out.payload_target);  // from the next sample on
                });
    if (!r.completed && rep.failure.empty()) rep.failure = "the open loop's run failed: " + r.failure;
    return target;  // from open_at, one per sample
  };
  const std::vector<double> held = open_loop(0.0), stepped = open_loop(o.step);
  const size_t before = static_cast<size_t>(std::lround((step_at - open_at) / ts));
  double sum = 0.0;
  for (size_t i = 0; i < before && i < held.size(); ++i) sum += held[i];
  rep.settled_target = sum / static_cast<double>(std::max<size_t>(1, std::min(before, held.size())));
  for (size_t i = before; i < held.size() && i < stepped.size(); ++i) {
    rep.t.push_back(static_cast<double>(i - before) * ts);
    rep.h.push_back((stepped[i] - held[i]) / o.step);
  }
  rep.l1_gain = TotalVariation(rep.h);
  double tail = 0.0;
  int tail_n = 0;
  for (size_t i = 0; i < rep.h.size(); ++i) {
    rep.peak_gain = std::max(rep.peak_gain, std::abs(rep.h[i]));
    if (rep.t[i] >= o.record_s - 2.0) tail += rep.h[i], ++tail_n;
  }
  rep.dc_gain = tail / std::max(1, tail_n);
  rep.small_gain = rep.l1_gain < 1.0;

  // 2. The describing function: the scale driven sinusoidally about s0, the target's first
  // harmonic (projected onto sin and cos over whole periods after the first quarter of the run).
  const double w54 = controller::EstimatedTipFrequency(spec.to.x_t);
  for (double fw : o.df_frequencies) {
    for (double fa : o.df_amplitudes) {
      DescribingPoint p;
      p.omega = fw * w54;
      p.amplitude = fa * c.payload_rate / p.omega;
      const double period = 2.0 * M_PI / p.omega;
      const double cycles = std::max(4.0, std::min(o.df_cycles, std::floor(60.0 / period)));
      const double start = step_at + std::ceil(0.25 * cycles) * period;
      RunSpec driven = quiet;
      driven.duration = step_at + cycles * period + ts;
      std::complex<double> acc = 0.0;
      double mean = 0.0;
      int n = 0;
      std::vector<std::pair<double, double>> samples;  // (tau, target) over whole periods
      const RunResult r = RunLockstep(model, driven, &estimator, "", {},
                  [&](double t, const controller::ControllerOutput& out, controller::DeflectionController& ctrl) {
                    if (t < open_at - 0.5 * ts) return;
                    if (t >= start && t < step_at + cycles * period - 0.5 * ts)
                      samples.push_back({t - step_at, out.payload_target});
                    // What is held now is the next step's scale: s(tau) = s0 + a sin(w tau) from the step on.
                    const double next = t + ts - step_at;
                    ctrl.HoldPayloadScale(rep.settled_scale +
                                          (next >= -0.5 * ts ? p.amplitude * std::sin(p.omega * next) : 0.0));
                  });
      if (!r.completed && rep.failure.empty()) rep.failure = "a describing-function run failed: " + r.failure;
      for (const auto& [tau, v] : samples) mean += v, ++n;
      mean /= std::max(1, n);
      for (const auto& [tau, v] : samples) acc += (v - mean) * std::exp(std::complex<double>(0.0, -p.omega * tau));
      // s = s0 + a sin(w tau) = s0 + a Im e^{i w tau}: N = (2 / n) acc / (-i a).
      const std::complex<double> N = 2.0 / std::max(1, n) * acc / std::complex<double>(0.0, -p.amplitude);
      p.gain = std::abs(N);
      p.phase_deg = std::arg(N) * 180.0 / M_PI;
      rep.describing.push_back(p);
      if (p.gain > rep.describing_max.gain) rep.describing_max = p;
    }
  }

  // 3. The check in the time domain: a wrong scale held, then the loop closed.
  rest.duration = o.check_s;
  const double release = 5.0;
  std::vector<double> scale, time;
  const RunResult run = RunLockstep(
      model, rest, &estimator, "", {},
      [&](double t, const controller::ControllerOutput& out, controller::DeflectionController& ctrl) {
        ctrl.HoldPayloadScale(t < release - 0.5 * ts ? o.start_scale : NAN);
        time.push_back(t);
        scale.push_back(out.payload_scale);
        rep.check_final_target = out.payload_target;
      });
  rep.check_final_scale = scale.empty() ? NAN : scale.back();
  for (size_t i = 0; i < scale.size(); ++i) {
    if (time[i] >= release && std::abs(scale[i] - rep.check_final_scale) > 1e-3) rep.converged_s = time[i] - release;
  }
  const std::vector<metrics::JudgedSignal> tip{{"tip z", &run.tip_z}, {"tip x", &run.tip_x}};
  rep.check_verdict = run.completed ? metrics::Judge(run.time, tip, release, {spec.verdict.band, spec.verdict.window})
                                    : metrics::Failed(metrics::Verdict::kDiverged, run.failure);
  return rep;
}

}  // namespace crane::studies
