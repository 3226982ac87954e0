// crane stability: the largest k_pL that keeps the dynamic compensator's loop
// stable across x_t, from the linearized plant closed with the controller at
// 100 Hz, checked by nonlinear lockstep impulse runs on each side of it;
// the table, a CSV, and a plot of the margin against x_t.
#include <fmt/format.h>

#include <filesystem>

#include "apps/cli.h"
#include "core/atomic_file.h"
#include "kinematics/kinematics.h"
#include "controller/kinematics/nominal.h"
#include "renders/gl_context.h"
#include "renders/plots.h"
#include "studies/stability.h"
#include "controller/paper_parameters.h"

namespace crane::apps {

namespace {

struct StabilityArgs {
  double xt_from = 2.0, xt_to = 4.6, xt_step = 0.4;
  double payload = controller::kNominalPayloadKg, below = 0.8, above = 1.25, duration = 30.0, check_force = 400.0;
  std::string time_domain = "on", valve = "real", model, out = "out/stability";
  bool json = false, no_plot = false;
  int jobs = 0;
};

using nlohmann::ordered_json;

ordered_json Num(double v) { return std::isfinite(v) ? ordered_json(v) : ordered_json(nullptr); }

ordered_json RunJson(const studies::EnvelopeFit& f, double k) {
  return {{"k_pl_per_bar", Num(k)},
          {"verdict", f.verdict},
          {"growth_rate_per_s", Num(f.growth_rate)},
          {"omega_rad_s", Num(f.omega)},
          {"first_window_bar", Num(f.first_bar)},
          {"last_window_bar", Num(f.last_bar)},
          {"windows", f.windows},
          {"u_comp_saturated", f.saturated}};
}

ordered_json ReportJson(const studies::StabilityReport& r, const studies::StabilityOptions& o) {
  ordered_json rows = ordered_json::array();
  for (const auto& row : r.rows) {
    ordered_json j = {{"x_t_m", row.x_t},
                      {"omega_eq54_rad_s", row.omega_f},
                      {"static_load_pressure_bar", row.p_load_bar},
                      {"margin_k_pl_per_bar", Num(row.margin.k_pl)},
                      {"crossing_omega_rad_s", Num(row.margin.crossing_omega)},
                      {"crossing_damped_rad_s", Num(row.margin.crossing_frequency)},
                      {"rho_open", Num(row.margin.rho_open)},
                      {"drift_modes", row.margin.drift_modes},
                      {"drift_modes_at_margin", row.margin.drift_modes_at_margin},
                      {"drift_growth_shipped_per_s", Num(row.drift_growth_shipped)},
                      {"shipped_k_pl_per_bar", row.shipped_k_pl},
                      {"rho_shipped", Num(row.rho_shipped)},
                      {"first_mode_open", {{"omega_rad_s", Num(row.open_mode.omega)},
                                           {"damping_ratio", Num(row.open_mode.damping_ratio)}}},
                      {"first_mode_shipped", {{"omega_rad_s", Num(row.shipped_mode.omega)},
                                              {"damping_ratio", Num(row.shipped_mode.damping_ratio)}}}};
    nlohmann::ordered_json modes = nlohmann::ordered_json::array();
    for (const auto& m : row.shipped_modes) {
      modes.push_back(
          {{"omega_rad_s", Num(m.omega)},
           {"damped_rad_s", Num(m.omega * std::sqrt(std::max(0.0, 1.0 - m.damping_ratio * m.damping_ratio)))},
           {"damping_ratio", Num(m.damping_ratio)}});
    }
    j["closed_loop_modes_shipped"] = modes;
    if (row.ran_time_domain) {
      j["time_domain"] = {{"shipped", RunJson(row.shipped_run, row.shipped_k_pl)},
                          {"shipped_damping_ratio", Num(row.shipped_damping_nonlinear)},
                          {"below", RunJson(row.below_run, o.below * row.margin.k_pl)},
                          {"above", RunJson(row.above_run, o.above * row.margin.k_pl)}};
    }
    rows.push_back(j);
  }
  return {{"model", r.model},
          {"pose", {{"x_m", o.x_m}, {"x_k", o.x_k}}},
          {"payload_kg", o.payload_kg},
          {"below", o.below},
          {"above", o.above},
          {"check_impulse_n", o.check_force},
          {"check_valve", o.linear_valve ? "linear" : "real"},
          {"duration_s", o.duration_s},
          {"rows", rows},
          {"simulated_s", r.simulated_s},
          {"wall_s", r.wall_s}};
}

std::string F(double v, const char* fmt_spec) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(fmt_spec), v) : std::string("-");
}

// "grows +0.52/s 61" : the verdict, sigma [1/s] and the oscillation's frequency [rad/s]; * u_comp saturated.
std::string RunCell(const studies::EnvelopeFit& f) {
  if (f.verdict.empty()) return "-";
  if (f.verdict != "grows" && f.verdict != "decays" && f.verdict != "persists") return f.verdict;
  return fmt::format("{:>8} {:>6} {:>5}{}", f.verdict, F(f.growth_rate, "{:+.2f}"), F(f.omega, "{:.1f}"),
                     f.saturated ? "*" : " ");
}

std::string Csv(const studies::StabilityReport& r, const studies::StabilityOptions& o) {
  std::string s =
      "x_t_m,omega_eq54_rad_s,margin_k_pl_per_bar,crossing_omega_rad_s,rho_shipped,zeta_open,zeta_shipped_linear,"
      "shipped_k_pl_per_bar,zeta_shipped_nonlinear,k_below_per_bar,verdict_below,k_above_per_bar,verdict_above,"
      "growth_below_per_s,growth_above_per_s,omega_below_rad_s,omega_above_rad_s\n";
  auto g = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(""); };
  for (const auto& row : r.rows) {
    s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", g(row.x_t), g(row.omega_f),
                     g(row.margin.k_pl), g(row.margin.crossing_omega), g(row.rho_shipped),
                     g(row.open_mode.damping_ratio), g(row.shipped_mode.damping_ratio), g(row.shipped_k_pl),
                     g(row.shipped_damping_nonlinear), g(o.below * row.margin.k_pl), row.below_run.verdict,
                     g(o.above * row.margin.k_pl), row.above_run.verdict, g(row.below_run.growth_rate),
                     g(row.above_run.growth_rate), g(row.below_run.omega), g(row.above_run.omega));
  }
  return s;
}

void PrintTable(const studies::StabilityReport& r, const studies::StabilityOptions& o) {
  fmt::print("dynamic compensator stability: pose x_m {} m, x_k {} m, payload {} kg, position control off\n", o.x_m,
             o.x_k, o.payload_kg);
  fmt::print("linear: the plant by mjd_transitionFD at rest, 10 steps per 10 ms period, closed with the bandpass\n"
             "and k_pL; nonlinear: lockstep impulse runs of {} s, the envelope of p_L after the impulse\n\n",
             o.duration_s);
  const std::string below = fmt::format("{:.2f} x k_pL max", o.below),
                    above = fmt::format("{:.2f} x k_pL max", o.above);
  fmt::print("{:>5} {:>7} {:>8} {:>7} | {:>6} {:>6} {:>6} | {:>22} {:>22}\n", "x_t", "w_eq54", "k_pL max", "w_cross",
             "zeta", "zeta", "zeta", below, above);
  fmt::print("{:>5} {:>7} {:>8} {:>7} | {:>6} {:>6} {:>6} | {:>22} {:>22}\n", "[m]", "[rad/s]", "[1/bar]", "[rad/s]",
             "open", "lin", "nonlin", "sigma [1/s] w [rad/s]", "sigma [1/s] w [rad/s]");
  for (const auto& row : r.rows) {
    fmt::print("{:>5.2f} {:>7.3f} {:>8} {:>7} | {:>6} {:>6} {:>6} | {:>22} {:>22}\n", row.x_t, row.omega_f,
               F(row.margin.k_pl, "{:.4f}"), F(row.margin.crossing_omega, "{:.1f}"),
               F(row.open_mode.damping_ratio, "{:.3f}"), F(row.shipped_mode.damping_ratio, "{:.3f}"),
               F(row.shipped_damping_nonlinear, "{:.3f}"), RunCell(row.below_run), RunCell(row.above_run));
  }
  const double shipped = r.rows.empty() ? 0.0 : r.rows[0].shipped_k_pl;
  fmt::print("\n  k_pL max: the largest k_pL with every closed-loop eigenvalue inside the unit circle, {} eigenvalues\n"
             "  slower than 0.1 1/s left out (at z = 1 to within 0.005 1/s: the positions nothing regulates with\n"
             "  position control off, the oil locked in the closed chambers); w_cross: |s| of the pair that leaves\n"
             "  the circle there. zeta: the first vertical mode's damping ratio, open loop and at the shipped\n"
             "  k_pL = {} / bar (linear), and the nonlinear impulse run's there (Figure 29's 4000 N for 0.1 s, the\n"
             "  decay of tip z). Beside the margin: impulse {} N for 0.1 s, valve {}; p_L's peak-to-peak in 1 s\n"
             "  windows: decays (last < 0.1 x first), grows (last > first) or persists; sigma: its fitted growth\n"
             "  rate over the run, w: its frequency in the last 5 s; * u_comp reached its clamp.\n",
             r.rows.empty() ? 0 : r.rows[0].margin.drift_modes, shipped, o.check_force,
             o.linear_valve ? "linear (no overlap, eq. 66 off)" : "real");
  fmt::print("\n  {:.0f} s simulated, {:.2f} s of wall time\n", r.simulated_s, r.wall_s);
}

}  // namespace

Action AddStability(CLI::App& sub) {
  auto o = std::make_shared<StabilityArgs>();
  sub.add_option("--xt-from", o->xt_from, "First telescope length x_t [m]")->capture_default_str();
  sub.add_option("--xt-to", o->xt_to, "Last x_t [m]")->capture_default_str();
  sub.add_option("--xt-step", o->xt_step, "Step of x_t [m]")->capture_default_str();
  sub.add_option("--payload", o->payload, "Payload [kg]")->capture_default_str();
  sub.add_option("--below", o->below, "Time-domain run below the margin: this times k_pL max [-]")
      ->capture_default_str();
  sub.add_option("--above", o->above, "Time-domain run above the margin: this times k_pL max [-]")
      ->capture_default_str();
  sub.add_option("--check-impulse", o->check_force,
                 "Upward force on the payload for 0.1 s in the runs beside the margin [N]")
      ->capture_default_str();
  sub.add_option("--duration", o->duration, "Simulated time of each time-domain run [s]")->capture_default_str();
  sub.add_option("--time-domain", o->time_domain, "on: check the margin by nonlinear runs; off: linear analysis only")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  sub.add_option("--valve", o->valve,
                 "real: the runs beside the margin on the crane as it is; linear: on the valve the linearization "
                 "has (main valve without overlap, eq. 66 off)")
      ->check(CLI::IsMember({"real", "linear"}))
      ->capture_default_str();
  sub.add_option("--model", o->model, "MJCF file of the crane (default: the shipped one)");
  sub.add_option("--out", o->out, "Output folder for stability.csv, stability.json and stability.png")
      ->capture_default_str();
  sub.add_option("--jobs", o->jobs, "Poses and runs in parallel (default: one per core)")
      ->check(CLI::NonNegativeNumber);
  sub.add_flag("--no-plots", o->no_plot, "Do not draw stability.png (as render's --no-plots)");
  sub.add_flag("--no-plot", o->no_plot)->group("");  // the old spelling, hidden
  sub.add_flag("--json", o->json, "Print the report as JSON");
  return [o]() -> int {
    studies::StabilityOptions s;
    auto check_xt = [&](const char* option, double v) {
      const std::string bad = kinematics::CheckStroke(controller::NominalGeometry(), {s.x_m, s.x_k, v});
      if (!std::isfinite(v) || !bad.empty()) {
        throw InputError(fmt::format("{} {}: {}", option, v, bad.empty() ? "not a number" : bad));
      }
    };
    check_xt("--xt-from", o->xt_from);
    check_xt("--xt-to", o->xt_to);
    if (!(o->xt_to >= o->xt_from)) {
      throw InputError(fmt::format("--xt-to {}: must not be below --xt-from {}", o->xt_to, o->xt_from));
    }
    if (!(o->xt_step > 0.0) || (o->xt_to - o->xt_from) / o->xt_step > 200.0) {
      throw InputError(fmt::format("--xt-step {}: must be positive and give at most 200 poses", o->xt_step));
    }
    if (!(o->payload >= 0.0 && o->payload <= 5000.0)) {
      throw InputError(fmt::format("--payload {}: must be in [0, 5000] kg", o->payload));
    }
    if (!(o->below > 0.0 && o->below < 1.0)) throw InputError(fmt::format("--below {}: must be in (0, 1)", o->below));
    if (!(o->above > 1.0 && o->above <= 10.0))
      throw InputError(fmt::format("--above {}: must be in (1, 10]", o->above));
    if (!(o->duration >= 5.0 && o->duration <= 3600.0)) {
      throw InputError(fmt::format("--duration {}: must be in [5, 3600] s (the impulse is at 2 s)", o->duration));
    }
    if (!(o->check_force > 0.0 && o->check_force <= 20000.0)) {
      throw InputError(fmt::format("--check-impulse {}: must be in (0, 20000] N", o->check_force));
    }
    s.check_force = o->check_force;
    s.xt_from = o->xt_from;
    s.xt_to = o->xt_to;
    s.xt_step = o->xt_step;
    s.payload_kg = o->payload;
    s.below = o->below;
    s.above = o->above;
    s.duration_s = o->duration;
    s.time_domain = o->time_domain == "on";
    s.linear_valve = o->valve == "linear";
    s.model_path = o->model;
    s.jobs = o->jobs;

    const studies::StabilityReport r = studies::RunStability(s);
    const ordered_json j = ReportJson(r, s);
    std::vector<std::string> wrote;
    if (!o->out.empty()) {
      std::error_code ec;
      std::filesystem::create_directories(o->out, ec);
      if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", o->out, ec.message()));
      const std::string csv = o->out + "/stability.csv", js = o->out + "/stability.json";
      io::WriteFileAtomically(csv, Csv(r, s));
      io::WriteFileAtomically(js, j.dump(2) + "\n");
      wrote = {csv, js};
      if (!o->no_plot) {
        if (!renders::GnuplotAvailable()) {
          fmt::print(stderr, "crane stability: gnuplot is not installed: no plot (apt-get install gnuplot-nox)\n");
        } else {
          try {
            wrote.push_back(renders::WriteStabilityPlot(csv, r.rows.empty() ? 0.0 : r.rows[0].shipped_k_pl,
                                                        s.below, s.above, o->out + "/stability.png"));
          } catch (const renders::RenderError& e) {  // the tables are written: a failed plot is reported
            fmt::print(stderr, "crane stability: no plot: {}\n", e.what());
          }
        }
      }
    }
    if (o->json) {
      fmt::print("{}\n", j.dump(2));
    } else {
      PrintTable(r, s);
      for (const auto& w : wrote) fmt::print("  wrote {}\n", w);
    }
    // A pose without a finite margin or a time-domain run that failed is not a failed check: reported.
    return 0;
  };
}

}  // namespace crane::apps
