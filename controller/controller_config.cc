#include "controller/controller_config.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "core/errors.h"

namespace crane::controller {
namespace {

// [lo, hi] (or (lo, hi] with lo_open) in `unit`, the message as a scenario file's range error reads
// without the file and line: the struct has none (an option or a study may have built it).
void Check(const std::string& key, double v, double lo, double hi, const char* unit, bool lo_open = false) {
  if (std::isfinite(v) && v >= lo && v <= hi && !(lo_open && v == lo)) return;
  const char* space = *unit ? " " : "";
  throw InputError(fmt::format("{}: {} is outside {}{}, {}]{}{}", key, v, lo_open ? "(" : "[", lo, hi, space, unit),
                   key);
}

void CheckTriple(const std::string& key, const std::array<double, 3>& v, double lo, double hi, const char* unit) {
  for (int i = 0; i < 3; ++i) Check(fmt::format("{}[{}]", key, i), v[i], lo, hi, unit);
}

}  // namespace

// The scenario keys' ranges (scenario/scenario.cc reads the same keys with the same bounds, and
// names the file and line); the fields no scenario sets by the struct's names.
void ControllerConfig::Validate() const {
  CheckTriple("controller.kp", kp, 0.0, 1000.0, "1/m");
  CheckTriple("controller.ki", ki, 0.0, 1000.0, "1/(m s)");
  CheckTriple("controller.kff_out", kff_out, 0.0, 1000.0, "s/m");
  CheckTriple("controller.kff_in", kff_in, 0.0, 1000.0, "s/m");
  Check("controller.integral_band", integral_band, 0.0, 1.0, "m", true);
  Check("controller.integral_limit", integral_limit, 0.0, 1.0, "");
  Check("controller.integral_deadzone", integral_deadzone, 0.0, 0.01, "m");
  Check("controller.integral_preload", integral_preload, 0.0, 1.0, "");
  CheckTriple("controller.integral_settle_time", integral_settle_time, 0.0, 1000.0, "s");
  Check("controller.integral_settle_window", integral_settle_window, 0.0, 1000.0, "s");
  Check("controller.compression_bulk_modulus", compression.bulk_modulus, 1e7, 1e10, "Pa", true);
  Check("controller.compression.filter_s", compression.filter_s, 0.01, 100.0, "s");
  Check("controller.integral_rest_velocity", integral_rest_velocity, 0.0, 1e-3, "m/s");
  Check("controller.k_pl", k_pl, 0.0, 1.0, "1/bar");
  for (int i = 0; i < 3; ++i) {
    // Table 6's shape: u+ in [0, 1), u- in (-1, 0]; eq. 66 divides by the transition.
    Check(fmt::format("controller.deadband[{}].out", i), deadband[i].out, 0.0, 0.99, "");
    Check(fmt::format("controller.deadband[{}].in", i), deadband[i].in, -0.99, 0.0, "");
    // The scenario's one transition sets all three (SetTransition); the first is checked by its key.
    const std::string transition =
        i == 0 ? "controller.transition" : fmt::format("controller.deadband[{}].transition", i);
    Check(transition, deadband[i].transition, 0.0, 0.1, "", true);
  }
  Check("controller.deadband_scale", deadband_scale, 0.5, 1.5, "");
  CheckTriple("controller.deadband_adaptation_rate", deadband_adaptation_rate, 0.0, 1000.0, "1/(m s)");
  CheckTriple("controller.deadband_fade_in_rate", deadband_fade_in_rate, 0.0, 1000.0, "1/(m s)");
  Check("controller.deadband_fade_in_from", deadband_fade_in_from, 0.0, 1.0, "");
  Check("controller.deadband_adaptation_limit", deadband_adaptation_limit, 0.0, 0.9, "");
  Check("controller.deadband_adaptation_deadzone", deadband_adaptation_deadzone, 0.0, 0.01, "m");
  Check("controller.main_area_ratio", main_area_ratio, 0.0, 1.0, "", true);
  Check("controller.u_comp_limit", u_comp_limit, 0.0, 1.0, "");
  Check("controller.reference_change_limit", reference_change_limit, 0.0, 0.5, "m");
  Check("controller.payload_filter", payload_filter_s, 0.0, 100.0, "s", true);
  Check("controller.payload_quiet_band", payload_quiet_band, 0.0, 1000.0, "bar");
  Check("controller.payload_rate", payload_rate, 0.0, 100.0, "1/s");
  Check("controller.static_fade_in_s", static_fade_in_s, 0.0, 600.0, "s");
  const StiffnessAdaptationConfig& k = stiffness;
  Check("controller.stiffness_window", k.window_s, 0.0, 600.0, "s", true);
  Check("controller.stiffness_pulse", k.pulse, -1.0, 1.0, "");
  Check("controller.stiffness.pulse_start_s", k.pulse_start_s, 0.0, k.window_s, "s");
  Check("controller.stiffness.pulse_s", k.pulse_s, 0.0, k.window_s, "s");
  Check("controller.stiffness_reference_ratio", k.reference_ratio, 0.5, 2.0, "", true);
  Check("controller.stiffness_structure_mass", k.structure_mass_kg, 0.0, 1e5, "kg");
  Check("controller.stiffness_static_share", k.static_share, 0.0, 1.0, "", true);
  Check("controller.stiffness.skip_periods", k.skip_periods, 0.0, 1000.0, "");
  Check("controller.stiffness.min_periods", k.min_periods, 1.0, 1000.0, "");
  Check("controller.stiffness.min_scale", k.min_scale, 0.0, 1.0, "", true);
  Check("controller.stiffness.max_scale", k.max_scale, 1.0, 10.0, "");
  const FrequencyIdentifierConfig& id = identification;
  Check("controller.identification.min_ratio", id.min_ratio, 0.0, 1.0, "", true);
  Check("controller.identification.max_ratio", id.max_ratio, 1.0, 10.0, "");
  Check("controller.identification.min_amplitude_bar", id.min_amplitude_bar, 0.0, 1000.0, "bar", true);
  Check("controller.identification.quality", id.quality, 0.5, 100.0, "");
  Check("controller.identification.period_tolerance", id.period_tolerance, 0.0, 1.0, "", true);
  Check("controller.identification.max_damping_ratio", id.max_damping_ratio, 0.0, 1.0, "", true);
  Check("controller.identification.gain", id.gain, 0.0, 1.0, "", true);
}

}  // namespace crane::controller
