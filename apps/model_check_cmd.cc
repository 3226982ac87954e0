// crane model-check: measures the MJCF crane when it runs (nothing stored):
// the equilibrium deflection (a static solve) at the end of the laboratory path, the first vertical
// eigenfrequency against eq. 54, the geometry against the kinematics and, for
// the hydraulic model, the velocities at full command against Table 7 and the
// telescope's motion sequence.
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "apps/cli.h"
#include "controller/filter/tip_frequency.h"
#include "controller/kinematics/paper_paths.h"
#include "sim/analysis.h"
#include "studies/hydraulic_analysis.h"

namespace crane::apps {

namespace {
struct Options {
  std::string model = sim::DefaultModelPath();
  bool json = false;
};

// Section 7: the laboratory path's end (where 56.8 mm was measured) and start.
constexpr kinematics::CylinderPositions kLabStart = controller::kLabPathStart;
constexpr kinematics::CylinderPositions kLabEnd = controller::kLabPathEnd;
constexpr double kPaperDeflectionMm = 56.8;
}  // namespace

Action AddModelCheck(CLI::App& sub) {
  auto o = std::make_shared<Options>();
  sub.add_option("--model", o->model, "MJCF file of the crane")->capture_default_str();
  sub.add_flag("--json", o->json, "Print JSON");
  return [o]() -> int {
    auto model = sim::LoadModel(o->model);
    auto data = sim::MakeData(model.get());
    mjModel* m = model.get();
    mjData* d = data.get();
    const sim::CraneModel crane(m);
    const double payload = crane.NominalPayload();

    // The equilibrium deflection (the static solve; metrics/deflection.h), not the lockstep runs' static one.
    const auto defl = sim::SolveEquilibriumDeflection(m, d, crane, kLabEnd, payload);
    const double defl_mm = defl.z_mm;

    nlohmann::ordered_json freq = nlohmann::json::array();
    double worst_freq = 0.0;
    for (double xt : {2.9, 3.2, 3.5, 3.8, 4.1, 4.4, 4.6}) {
      const auto mode = sim::FirstVerticalMode(m, d, crane, {kLabStart.x_m, kLabStart.x_k, xt});
      const double paper = controller::EstimatedTipFrequency(xt);
      const double err = (mode.omega - paper) / paper * 100.0;
      worst_freq = std::max(worst_freq, std::abs(err));
      freq.push_back({{"x_t", xt}, {"model_rad_s", mode.omega}, {"paper_rad_s", paper}, {"error_pct", err},
                      {"damping_ratio", mode.damping_ratio}, {"tip_mass_kg", mode.tip_mass}});
    }
    const auto geo = sim::CheckGeometry(m, d, crane, controller::NominalGeometry(), 6);
    const double inverse_err = kinematics::PolynomialInverseMaxError(controller::NominalGeometry(), 200);

    // Hydraulics: 1/k_ff within 5%, the telescope's over its full stroke (its four stages move in
    // sequence at two speeds and k_ff is one number: docs/model.md, "1/k_ff for the telescope");
    // each pair of stages is reported beside it, bounded at 15% (the circuit's stage dependence).
    nlohmann::ordered_json feedforward, sequence;
    bool ok_ff = true;
    if (crane.hydraulic()) {
      for (const auto& f : studies::MeasureFeedforward(m, d, crane)) {
        const std::string name = f.name;
        const std::string circuit = f.circuit == 0 ? "main" : f.circuit == 1 ? "knuckle" : "telescope";
        const char* dir = f.command > 0 ? "out" : "in";
        auto& e = feedforward[circuit][dir];
        if (f.circuit == 2) {
          ok_ff = ok_ff && std::abs(f.error_pct) <= 15.0;
          const std::string pair = name == "telescope stages 3-4" ? "stages_3_4" : "stages_1_2";
          e[pair + "_m_s"] = f.model_m_s;
          e[pair + "_error_pct"] = f.error_pct;
          e["stages_tolerance_pct"] = 15.0;
        } else {
          ok_ff = ok_ff && std::abs(f.error_pct) <= 5.0;
          e["model_m_s"] = f.model_m_s;
          e["paper_m_s"] = f.paper_m_s;
          e["error_pct"] = f.error_pct;
          e["tolerance_pct"] = 5.0;
        }
      }
      for (double u : {1.0, -1.0}) {
        const auto t = studies::MeasureTelescopeSequence(m, d, crane, u);
        const char* dir = u > 0 ? "out" : "in";
        sequence[dir] = {{"order", t.order}, {"start_s", t.start_s}, {"end_s", t.end_s}};
        const auto paper = studies::PaperFeedforwardVelocity(2);
        const double p = u > 0 ? paper.out : paper.in;
        const double err = 100.0 * (t.stroke_mean_m_s - p) / p;
        ok_ff = ok_ff && std::abs(err) <= 5.0;  // false for NaN too: the stroke did not finish
        auto& e = feedforward["telescope"][dir];
        e["model_m_s"] = t.stroke_mean_m_s;
        e["paper_m_s"] = p;
        e["error_pct"] = err;
        e["tolerance_pct"] = 5.0;
        e["model_is"] = "full stroke mean";
      }
    }

    const double defl_err = (defl_mm - kPaperDeflectionMm) / kPaperDeflectionMm * 100.0;
    const bool ok_defl = std::abs(defl_err) <= 5.0, ok_freq = worst_freq <= 10.0,
               ok_fk = geo.fk_max_error <= 1e-4, ok_inv = inverse_err <= 2e-3;
    nlohmann::ordered_json out;
    out["model"] = o->model;
    out["mujoco_version"] = mj_versionString();
    out["payload_kg"] = payload;
    out["equilibrium_deflection_mm"] = defl_mm;
    out["equilibrium_deflection_paper_mm"] = kPaperDeflectionMm;
    out["equilibrium_deflection_error_pct"] = defl_err;
    out["equilibrium_deflection_x_mm"] = defl.x_mm;
    out["natural_frequency"] = freq;
    out["natural_frequency_max_error_pct"] = worst_freq;
    out["fk_max_error_mm"] = geo.fk_max_error * 1000.0;
    out["pin_max_mismatch_mm"] = geo.pin_max_mismatch * 1000.0;
    out["geometry_poses"] = geo.poses;
    out["actuator_inverse_max_error_mm"] = inverse_err * 1000.0;
    out["hydraulic"] = crane.hydraulic();
    out["feedforward_velocity"] = feedforward;
    out["telescope_sequence"] = sequence;
    out["checks"] = {{"equilibrium_deflection_within_5pct", ok_defl},
                     {"natural_frequency_within_10pct", ok_freq},
                     {"fk_within_0.1mm", ok_fk},
                     {"actuator_inverse_within_2mm", ok_inv},
                     {"feedforward_velocity_within_tolerance", ok_ff}};
    const bool ok = ok_defl && ok_freq && ok_fk && ok_inv && ok_ff;
    out["pass"] = ok;
    if (o->json) {
      fmt::print("{}\n", out.dump(2));
    } else {
      fmt::print("model          {}\nMuJoCo         {}\n", o->model, mj_versionString());
      fmt::print("equilibrium deflection (static solve) at the laboratory path's end, {} kg: {:.2f} mm "
                 "(paper {:.1f} mm, {:+.1f}%)\n",
                 payload, defl_mm, kPaperDeflectionMm, defl_err);
      fmt::print("first vertical eigenfrequency at x_m {}, x_k {}:\n", kLabStart.x_m, kLabStart.x_k);
      fmt::print("  x_t [m]  model [rad/s]  eq. 54 [rad/s]  error   damping ratio\n");
      for (const auto& f : freq) {
        fmt::print("  {:5.2f}    {:8.3f}       {:8.3f}      {:+5.1f}%   {:.3f}\n", f["x_t"].get<double>(),
                   f["model_rad_s"].get<double>(), f["paper_rad_s"].get<double>(), f["error_pct"].get<double>(),
                   f["damping_ratio"].get<double>());
      }
      fmt::print("tip vs eq. 3-4 (rigid, no load, {} poses): max {:.2e} mm; linkage pins max gap {:.2e} mm\n",
                 geo.poses, geo.fk_max_error * 1000.0, geo.pin_max_mismatch * 1000.0);
      fmt::print("Table 4 polynomials vs exact inverse over the strokes: max {:.3f} mm\n", inverse_err * 1000.0);
      if (crane.hydraulic()) {
        fmt::print("velocity at full command (paper: 1/k_ff of Table 7):\n");
        fmt::print("  cylinder   dir   model [m/s]  paper [m/s]  error\n");
        for (const auto& [name, dirs] : feedforward.items()) {
          for (const auto& [dir, e] : dirs.items()) {
            fmt::print("  {:9}  {:4}   {:9.4f}    {:9.4f}   {:+5.1f}%  (tolerance {}%)\n", name, dir,
                       e["model_m_s"].get<double>(), e["paper_m_s"].get<double>(), e["error_pct"].get<double>(),
                       e["tolerance_pct"].get<double>());
            for (const char* pair : {"stages_1_2", "stages_3_4"}) {
              if (!e.contains(std::string(pair) + "_m_s")) continue;
              fmt::print("  {:9}  {:4}   {:9.4f}    {:9.4f}   {:+5.1f}%  ({} moving, tolerance {}%)\n", "", "",
                         e[std::string(pair) + "_m_s"].get<double>(), e["paper_m_s"].get<double>(),
                         e[std::string(pair) + "_error_pct"].get<double>(),
                         pair[7] == '1' ? "stages 1-2" : "stages 3-4", e["stages_tolerance_pct"].get<double>());
            }
          }
        }
        for (const auto& [dir, t] : sequence.items()) {
          auto times = [](const nlohmann::ordered_json& v) {
            std::string s;
            for (const auto& x : v) s += x.is_number() ? fmt::format(" {:.2f}", x.get<double>()) : " never";
            return s;
          };
          fmt::print("telescope {:3}: stages start in the order {}; start [s]{}; end [s]{}\n", dir, t["order"].dump(),
                     times(t["start_s"]), times(t["end_s"]));
        }
      }
      fmt::print("{}\n", ok ? "PASS" : "FAIL");
    }
    return ok ? 0 : 1;
  };
}

}  // namespace crane::apps
