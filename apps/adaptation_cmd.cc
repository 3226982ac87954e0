// crane adaptation-loop SCENARIO: the payload adaptation's loop at rest at the scenario's path end
// (studies/adaptation_loop.h): its open-loop step response, the small-gain bound, and a check with
// the loop closed from a wrong scale.
#include <fmt/format.h>

#include "apps/cli.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/adaptation_loop.h"

namespace crane::apps {

namespace {
struct AdaptationArgs {
  std::string scenario;
  studies::AdaptationLoopOptions o;
  bool json = false;
};

nlohmann::ordered_json Json(const std::string& file, const studies::AdaptationLoopReport& r) {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  return {{"scenario", file},
          {"pose_m", {r.pose.x_m, r.pose.x_k, r.pose.x_t}},
          {"payload_kg", r.payload_kg},
          {"settled_scale", num(r.settled_scale)},
          {"settled_target", num(r.settled_target)},
          {"dc_gain", num(r.dc_gain)},
          {"l1_gain", num(r.l1_gain)},
          {"peak_gain", num(r.peak_gain)},
          {"small_gain", r.small_gain},
          {"failure", r.failure},
          {"describing_max", {{"omega_rad_s", r.describing_max.omega}, {"amplitude", r.describing_max.amplitude},
                              {"gain", r.describing_max.gain}, {"phase_deg", r.describing_max.phase_deg}}},
          {"check",
           {{"final_scale", num(r.check_final_scale)},
            {"final_target", num(r.check_final_target)},
            {"converged_s", num(r.converged_s)},
            {"verdict", metrics::VerdictName(r.check_verdict.verdict)},
            {"verdict_reason", r.check_verdict.reason}}}};
}
}  // namespace

Action AddAdaptationLoop(CLI::App& sub) {
  auto a = std::make_shared<AdaptationArgs>();
  sub.add_option("scenario", a->scenario,
                 "Scenario file: its crane, controller and sensors; the crane rests at its path's end")
      ->required();
  sub.add_option("--step", a->o.step, "The scale's step in the open loop [-]")->capture_default_str();
  sub.add_option("--settle", a->o.settle_s, "Closed loop at rest before the step [s]")->capture_default_str();
  sub.add_option("--record", a->o.record_s, "The open loop's response recorded after the step [s]")
      ->capture_default_str();
  sub.add_option("--start-scale", a->o.start_scale, "The check's wrong scale, held for 5 s [-]")->capture_default_str();
  sub.add_option("--check", a->o.check_s, "The check's length [s]")->capture_default_str();
  sub.add_flag("--json", a->json, "Print the report as JSON");
  sub.footer("Exit codes: 0 the loop meets the small-gain bound (l1 gain < 1) and the check settles at its fixed\n"
             "point; 1 it does not (said why); 2 bad input.");
  return [a]() -> int {
    const auto& o = a->o;
    if (!(std::abs(o.step) >= 1e-3 && std::abs(o.step) <= 0.5))
      throw InputError(fmt::format("--step {}: |step| must be in [0.001, 0.5]", o.step));
    if (!(o.settle_s >= 5.0 && o.settle_s <= 600.0))
      throw InputError(fmt::format("--settle {}: must be in [5, 600] s", o.settle_s));
    if (!(o.record_s >= 5.0 && o.record_s <= 600.0))
      throw InputError(fmt::format("--record {}: must be in [5, 600] s", o.record_s));
    if (!(o.start_scale >= 0.0 && o.start_scale <= 1.5))
      throw InputError(fmt::format("--start-scale {}: must be in [0, 1.5]", o.start_scale));
    if (!(o.check_s >= 15.0 && o.check_s <= 600.0))
      throw InputError(fmt::format("--check {}: must be in [15, 600] s", o.check_s));
    const scenario::Scenario sc = scenario::LoadScenario(a->scenario);
    const std::optional<controller::DeflectionEstimator> est = scenario::EstimatorFor(sc);
    const auto& c = sc.run.controller;
    if (!c.static_compensation || !c.payload_adaptation || !est || !est->payload_model()) {
      throw InputError(
          fmt::format("{}: the payload adaptation is off here (it needs controller.static_compensation and "
                      "payload_adaptation, and weights with a payload model)",
                      a->scenario));
    }
    auto model =
        sim::LoadModel(sc.model_path.empty() ? sim::DefaultModelPath() : sc.model_path, sc.run.plugin_overrides);
    const auto r = studies::AnalyseAdaptationLoop(model.get(), sc.run, *est, o);
    const bool settles = r.check_verdict.ok() && std::abs(r.check_final_scale - r.settled_scale) <= 1e-2;
    if (a->json) {
      fmt::print("{}\n", Json(a->scenario, r).dump(2));
    } else {
      fmt::print("payload adaptation's loop: {} at rest at x = [{}, {}, {}] m, payload {} kg\n", a->scenario,
                 r.pose.x_m, r.pose.x_k, r.pose.x_t, r.payload_kg);
      fmt::print("  closed loop at rest: scale {:.4f}, target {:.4f}\n", r.settled_scale, r.settled_target);
      fmt::print(
          "  open loop, scale stepped by {}: dT/ds {:.4f} (quasi-static), peak |h| {:.4f}, l1 gain {:.4f} -> {}\n",
          o.step, r.dc_gain, r.peak_gain, r.l1_gain,
          r.small_gain ? "stable by the small-gain bound" : "the small-gain bound does not hold");
      if (!r.describing.empty()) {
        fmt::print(
            "  describing function N(a, w) of the open loop (the scale driven as s0 + a sin w t), |N| / arg N "
            "[deg]:\n");
        fmt::print("  {:>8} {:>10}", "w", "a");
        for (const auto& p : r.describing) {
          if (&p == &r.describing.front() || p.omega != (&p - 1)->omega) fmt::print("\n  {:>8.3f}", p.omega);
          fmt::print("   a {:.4f}: {:.3f} / {:+.0f}", p.amplitude, p.gain, p.phase_deg);
        }
        fmt::print("\n  largest |N| {:.3f} at w {:.3f} rad/s, a {:.4f}{}\n", r.describing_max.gain,
                   r.describing_max.omega, r.describing_max.amplitude,
                   r.describing_max.gain >= 1.0 ? ": a limit cycle is possible there" : ": below 1 over the grid");
      }
      fmt::print("  check, scale {} held 5 s then the loop closed: scale {:.4f} (target {:.4f}), within 1e-3 after "
                 "{:.1f} s; {}: {}\n",
                 o.start_scale, r.check_final_scale, r.check_final_target, r.converged_s,
                 metrics::VerdictName(r.check_verdict.verdict), r.check_verdict.reason);
    }
    if (!r.failure.empty()) {
      fmt::print(stderr, "crane adaptation-loop: {}: the figures mean nothing\n", r.failure);
      return 1;
    }
    if (r.peak_gain < 1e-6) {
      fmt::print(stderr,
                 "crane adaptation-loop: the step did not move the estimate (the references' change fell inside the\n"
                 "loops' deadzone): the bound says nothing here; try a larger --step\n");
      return 1;
    }
    return r.small_gain && r.describing_max.gain < 1.0 && settles ? 0 : 1;
  };
}

}  // namespace crane::apps
