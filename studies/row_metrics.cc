#include "studies/row_metrics.h"

#include <string>

namespace crane::studies {

using nlohmann::ordered_json;

Reference ReferenceOf(const RunResult& r, const RunSpec& spec) {
  Reference ref;
  ref.final_z = FinalTipZ(r);
  ref.time = r.time, ref.tip_x = r.tip_x, ref.tip_z = r.tip_z;
  ref.verdict = r.verdict;
  ref.decay = ImpulseDecay(r, spec);
  return ref;
}

void FillRow(ordered_json& row, const RunResult& r, const RunSpec& spec, const Reference& unloaded,
             const std::optional<Reference>& uncompensated) {
  ordered_json nulls = ordered_json::object();
  auto put = [&](const char* key, double v, const std::string& reason) {
    if (std::isfinite(v)) {
      row[key] = v;
    } else {
      row[key] = nullptr;
      if (!reason.empty()) nulls[key] = reason;
    }
  };
  row["ok"] = r.verdict.ok();
  row["verdict"] = metrics::VerdictName(r.verdict.verdict);
  row["verdict_reason"] = r.verdict.reason;
  row["failure"] = r.completed ? ordered_json(nullptr) : ordered_json(r.failure);
  const std::string incomplete = r.completed ? "" : "the run did not complete";
  const double zf = FinalTipZ(r);
  put("final_tip_z_m", zf, incomplete);
  put("final_tip_range_mm", FinalTipRangeMm(r), incomplete);
  // The paper's static metrics (studies/run_metrics.h): only between settled runs.
  const Judged unc_judged = uncompensated ? Judged{"the uncompensated reference run", uncompensated->final_z,
                                                   uncompensated->verdict}
                                           : Judged{};
  const StaticComparison st =
      CompareStatic({"this run", zf, r.verdict}, {"the unloaded reference run", unloaded.final_z, unloaded.verdict},
                    uncompensated ? &unc_judged : nullptr, spec.verdict.band);
  put("static_deflection_mm", st.deflection_mm, st.deflection_null);
  if (uncompensated) {
    put("reduction_pct", st.reduction_pct, st.reduction_null);
  } else {
    row["reduction_pct"] = nullptr;  // no compensator: nothing to reduce
  }
  // During the motion, against the unloaded run at the same time (studies/run_metrics.h).
  const auto [from, to] = MotionWindow(spec);
  const MotionDeviation mo = CompareMotion(Trace(r, "this run"), {&unloaded.time, &unloaded.tip_x, &unloaded.tip_z,
                                                                  "the unloaded reference run"}, from, to);
  put("motion_max_z_mm", mo.max_z_mm, mo.null);
  put("motion_rms_z_mm", mo.rms_z_mm, mo.null);
  put("motion_max_x_mm", mo.max_x_mm, mo.null);
  put("motion_rms_x_mm", mo.rms_x_mm, mo.null);
  // After an impulse: the decay's damping ratio, and, compensated, over the same plant's
  // uncompensated (the dynamic compensator's gain in damping).
  const DecayFit decay = ImpulseDecay(r, spec);
  const bool impulse = !spec.impulses.empty();
  put("damping_ratio", decay.damping_ratio, impulse ? decay.damping_reason : "");
  const double unc_zeta = uncompensated ? uncompensated->decay.damping_ratio : NAN;
  put("uncompensated_damping_ratio", unc_zeta, impulse && uncompensated ? uncompensated->decay.damping_reason : "");
  std::string gwhy;
  if (impulse && uncompensated)
    gwhy = !decay.damping_reason.empty() ? "damping_ratio is null"
                                         : (!std::isfinite(unc_zeta) ? "uncompensated_damping_ratio is null" : "");
  put("damping_gain", decay.damping_ratio / unc_zeta, gwhy);
  // What the data determine of the gain: the gain itself, or, when the compensated decay is
  // aperiodic (zeta >= max_zeta), max_zeta over the uncompensated zeta; null otherwise.
  std::string bwhy;
  if (impulse && uncompensated) {
    bwhy = !std::isfinite(unc_zeta)               ? "uncompensated_damping_ratio is null"
           : !std::isfinite(decay.zeta_lower_bound) ? "damping_ratio is null and the decay is not aperiodic"
                                                    : "";
  }
  put("damping_gain_lower_bound", decay.zeta_lower_bound / unc_zeta, bwhy);
  put("settling_time_s", decay.settling_time_s, impulse ? decay.settling_reason : "");
  // The tip's damped frequency after the impulse (the fit's), and the bandpass centre the
  // controller ended with (eq. 54, or identified online): how well the identification found the mode.
  put("ringing_omega_rad_s", decay.omega_d, impulse ? "no damped mode in the response" : "");
  put("bandpass_omega_rad_s", r.omega_f.empty() ? NAN : r.omega_f.back(), "");
  // The stiffness adaptation (controller/compensator/stiffness_adaptation.h): the scale it put on
  // the static compensation, and the first mode over eq. 54 it identified in its window.
  put("stiffness_scale", r.stiffness_scale, "");
  put("stiffness_ratio", r.stiffness_ratio,
      spec.controller.AdaptsStiffness() ? "no period accepted in the excitation window" : "");
  put("limit_cycle_amplitude_mm", r.verdict.amplitude * 1e3, "");
  put("limit_cycle_period_s", r.verdict.period, "");
  row["simulated_s"] = r.simulated_s;
  row["null_reasons"] = nulls;
}

}  // namespace crane::studies
