#include "studies/stability.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "controller/filter/tip_frequency.h"
#include "controller/load_pressure.h"
#include "core/parallel.h"
#include "sim/analysis.h"
#include "sim/linearize.h"
#include "sim/model.h"
#include "sim/plant.h"
#include "studies/experiments.h"
#include "studies/run_metrics.h"

namespace crane::studies {

using namespace crane::sim;  // the plant

Margin FindMargin(const LinearPlant& p, const LinearCompensator& c, double k_start, double k_cap, double tolerance) {
  Margin m;
  const SpectralRadius open = ClosedLoopRadius(p, c, 0.0);
  m.rho_open = open.rho;
  m.drift_modes = open.drift_modes;
  if (!(open.rho < 1.0)) {
    m.k_pl = 0.0;  // unstable without the compensator: no margin
    return m;
  }
  double lo = 0.0, hi = k_start;
  while (ClosedLoopRadius(p, c, hi).rho < 1.0) {
    lo = hi;
    hi *= 1.25;
    if (hi > k_cap) return m;  // stable up to the cap
  }
  while (hi - lo > tolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    (ClosedLoopRadius(p, c, mid).rho < 1.0 ? lo : hi) = mid;
  }
  m.k_pl = lo;
  m.drift_modes_at_margin = ClosedLoopRadius(p, c, lo).drift_modes;
  const SpectralRadius r = ClosedLoopRadius(p, c, hi);
  const std::complex<double> s = ToS(r.dominant, p.sample_time);
  m.crossing_omega = std::abs(s);
  m.crossing_frequency = std::abs(s.imag());
  return m;
}

EnvelopeFit FitEnvelope(const std::vector<double>& t, const std::vector<double>& p, double from, bool saturated) {
  EnvelopeFit f;
  f.saturated = saturated;
  constexpr double kWindow = 1.0;   // [s]: longer than the first mode's period (0.7-1.1 s)
  constexpr double kFloor = 0.01;   // [bar]: below, the valves' residue
  const double end = t.empty() ? from : t.back();
  std::vector<double> tw, lw;
  double omega_sum = 0.0;
  int omega_n = 0;
  size_t i = 0;
  for (double w0 = from; w0 + kWindow <= end + 1e-9; w0 += kWindow) {
    while (i < t.size() && t[i] < w0) ++i;
    size_t j = i;
    while (j < t.size() && t[j] < w0 + kWindow) ++j;
    if (j - i < 10) continue;
    // Detrend by least squares over the window.
    Eigen::MatrixXd a(j - i, 2);
    Eigen::VectorXd y(j - i);
    for (size_t k = i; k < j; ++k) a(k - i, 0) = 1.0, a(k - i, 1) = t[k] - w0, y(k - i) = p[k];
    const Eigen::Vector2d c = a.colPivHouseholderQr().solve(y);
    const Eigen::VectorXd r = y - a * c;
    const double amp = r.maxCoeff() - r.minCoeff();
    if (std::isnan(f.first_bar)) f.first_bar = amp;
    f.last_bar = amp;
    if (amp >= kFloor) tw.push_back(w0 + 0.5 * kWindow), lw.push_back(std::log(amp));
    if (w0 + kWindow > end - 5.0) {
      // Crossings of the residual, through a hysteresis of a tenth of the amplitude.
      int crossings = 0, sign = 0;
      double first = NAN, last = NAN;
      for (int k = 0; k < r.size(); ++k) {
        const int s = r(k) > 0.05 * amp ? 1 : r(k) < -0.05 * amp ? -1 : 0;
        if (s != 0 && s != sign) {
          if (sign != 0) {
            ++crossings;
            if (std::isnan(first)) first = t[i + k];
            last = t[i + k];
          }
          sign = s;
        }
      }
      if (crossings >= 3 && amp >= kFloor) omega_sum += M_PI * (crossings - 1) / (last - first), ++omega_n;
    }
  }
  f.windows = static_cast<int>(tw.size());
  if (omega_n > 0) f.omega = omega_sum / omega_n;
  if (tw.size() < 3) {
    f.verdict = std::string(1, '-');  // not `= "-"`: GCC 12's -Wrestrict false positive on that assignment
    return f;
  }
  Eigen::MatrixXd a(tw.size(), 2);
  Eigen::VectorXd y(tw.size());
  for (size_t k = 0; k < tw.size(); ++k) a(k, 0) = 1.0, a(k, 1) = tw[k], y(k) = lw[k];
  f.growth_rate = a.colPivHouseholderQr().solve(y)(1);
  f.verdict = f.last_bar < 0.1 * f.first_bar ? "decays" : f.last_bar > f.first_bar ? "grows" : "persists";
  return f;
}

std::vector<double> StabilityGrid(const StabilityOptions& o) {
  if (!(o.xt_step > 0.0)) throw InputError(fmt::format("x_t step {} m: must be positive", o.xt_step));
  if (!(o.xt_to >= o.xt_from))
    throw InputError(fmt::format("x_t from {} m to {} m: an empty range", o.xt_from, o.xt_to));
  std::vector<double> xs;
  for (int i = 0;; ++i) {
    const double x = o.xt_from + i * o.xt_step;
    if (x > o.xt_to + 1e-9) break;
    xs.push_back(std::round(x * 1e9) / 1e9);
    if (xs.size() > 200)
      throw InputError(fmt::format("x_t from {} to {} by {} m: more than 200 poses", o.xt_from, o.xt_to, o.xt_step));
  }
  if (xs.back() < o.xt_to - 1e-9) xs.push_back(o.xt_to);  // the range's end, off the step's grid
  return xs;
}

StabilityReport RunStability(const StabilityOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  StabilityReport report;
  report.model = o.model_path.empty() ? DefaultModelPath() : o.model_path;
  const auto grid = StabilityGrid(o);
  const double ts = controller::kControlPeriod;
  const double shipped = controller::ControllerConfig{}.k_pl;
  report.rows.resize(grid.size());
  ParallelFor(static_cast<int>(grid.size()), o.jobs, [&](int i, int) {
    StabilityRow& r = report.rows[i];
    r.x_t = grid[i];
    const kinematics::CylinderPositions pose{o.x_m, o.x_k, r.x_t};
    const LinearPlant plant = LinearizePlant(report.model, pose, o.payload_kg, ts);
    r.omega_f = controller::EstimatedTipFrequency(r.x_t);  // eq. 54 of the measured x_t
    const LinearCompensator comp = LinearizeCompensator(r.omega_f, ts);
    r.p_load_bar = plant.p_load_bar;
    r.margin = FindMargin(plant, comp);
    r.shipped_k_pl = shipped;
    const SpectralRadius at_shipped = ClosedLoopRadius(plant, comp, shipped);
    r.rho_shipped = at_shipped.rho;
    r.drift_growth_shipped = at_shipped.drift_growth;
    r.open_mode = ClosedLoopVerticalMode(plant, comp, 0.0);
    r.shipped_mode = ClosedLoopVerticalMode(plant, comp, shipped);
    const Eigen::VectorXcd z = ClosedLoopEigenvalues(plant, comp, shipped);
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      const std::complex<double> s = std::log(z(i)) / ts;
      if (s.imag() <= 0.05 || std::abs(s) < 0.5 || std::abs(s) > 25.0) continue;  // one of each pair
      r.shipped_modes.push_back({std::abs(s), -s.real() / std::abs(s), z(i)});
    }
    std::sort(r.shipped_modes.begin(), r.shipped_modes.end(),
              [](const ModeEstimate& a, const ModeEstimate& b) { return a.omega < b.omega; });
  });

  if (o.time_domain) {
    // Figure 29's run (scenarios/impulse/compensated.yaml) at each pose: the
    // shipped k_pL with its impulse, and `below`, `above` times the margin
    // with the smaller check impulse.
    const auto base = LoadModel(report.model);
    const auto linear_base = o.linear_valve ? LoadModel(report.model, {{"main", {{"deadband_scale", 0.0}}}}) : nullptr;
    const int main_act = base->actuator_actadr[CraneModel(base.get()).actuators()[0]];
    const double ratio = controller::ControllerConfig{}.main_area_ratio;
    struct Job {
      int row;
      int which;  // 0 shipped, 1 below, 2 above
      RunSpec spec;
    };
    std::vector<Job> jobs;
    for (int i = 0; i < static_cast<int>(report.rows.size()); ++i) {
      const StabilityRow& r = report.rows[i];
      ExperimentOptions e;
      e.name = "impulse";
      e.from = kinematics::CylinderPositions{o.x_m, o.x_k, r.x_t};
      e.payload_kg = o.payload_kg;
      e.duration_s = o.duration_s;
      e.model_path = o.model_path;
      const RunSpec on = ExperimentRuns(e)[1];
      const double ks[3] = {shipped, o.below * r.margin.k_pl, o.above * r.margin.k_pl};
      for (int w = 0; w < 3; ++w) {
        if (!std::isfinite(ks[w])) continue;
        Job j{i, w, on};
        j.spec.controller.k_pl = ks[w];
        if (w > 0) j.spec.impulses.at(0).force = o.check_force;
        if (w > 0 && o.linear_valve) j.spec.controller.deadband_compensation = false;
        j.spec.name = fmt::format("stability-xt{}-{}", r.x_t, w);
        jobs.push_back(std::move(j));
      }
    }
    struct Trace {
      std::vector<double> t, p_load_bar;
    };
    std::vector<RunResult> results(jobs.size());
    std::vector<Trace> traces(jobs.size());
    ParallelFor(static_cast<int>(jobs.size()), o.jobs, [&](int j, int) {
      Trace& tr = traces[j];
      tr.t.reserve(static_cast<size_t>(o.duration_s / base->opt.timestep) + 2);
      tr.p_load_bar.reserve(tr.t.capacity());
      const bool linear = o.linear_valve && jobs[j].which > 0;
      results[j] = RunLockstep(
          linear ? linear_base.get() : base.get(), jobs[j].spec, nullptr, "", [&](const mjModel*, const mjData* d) {
            tr.t.push_back(d->time);
            tr.p_load_bar.push_back(controller::LoadPressureBar(d->act[main_act + 2], d->act[main_act + 3], ratio));
          });
    });
    for (size_t j = 0; j < jobs.size(); ++j) {
      StabilityRow& r = report.rows[jobs[j].row];
      const RunSpec& s = jobs[j].spec;
      const RunResult& run = results[j];
      const double from = s.impulses.at(0).time + s.impulses.at(0).duration;
      bool saturated = false;
      for (size_t k = 0; k < run.u_comp.size(); ++k) {
        saturated |= run.time[k] >= from && std::abs(run.u_comp[k]) >= s.controller.u_comp_limit - 1e-9;
      }
      EnvelopeFit f = FitEnvelope(traces[j].t, traces[j].p_load_bar, from, saturated);
      if (!run.completed) f.verdict = "failed: " + run.failure;
      if (jobs[j].which == 0) {
        r.shipped_run = f;
        r.shipped_damping_nonlinear = ImpulseDecay(run, s).damping_ratio;
      } else {
        (jobs[j].which == 1 ? r.below_run : r.above_run) = f;
      }
      r.ran_time_domain = true;
      report.simulated_s += run.simulated_s;
    }
  }
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace crane::studies
