// ControllerConfig::Validate: the shipped configurations pass, and each value
// out of its range is refused naming its key, by the controller's constructor
// too (every path that builds a controller).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "controller/controller_config.h"
#include "controller/deflection_controller.h"
#include "core/errors.h"

namespace crane::controller {
namespace {

// The message of Validate's error ("" if none) and its key.
std::pair<std::string, std::string> ErrorOf(const ControllerConfig& c) {
  try {
    c.Validate();
  } catch (const InputError& e) {
    return {e.what(), e.key()};
  }
  return {"", ""};
}

TEST(ControllerConfigValidate, TheShippedConfigurationsPass) {
  EXPECT_NO_THROW(ControllerConfig{}.Validate());
  EXPECT_NO_THROW(ControllerConfig::Paper().Validate());
}

TEST(ControllerConfigValidate, EachRangeErrorNamesItsKey) {
  struct Case {
    const char* key;
    std::function<void(ControllerConfig&)> bad;
    const char* message;
  };
  const Case cases[] = {
      {"controller.kp[1]", [](ControllerConfig& c) { c.kp[1] = -1.0; },
       "controller.kp[1]: -1 is outside [0, 1000] 1/m"},
      {"controller.ki[2]", [](ControllerConfig& c) { c.ki[2] = NAN; },
       "controller.ki[2]: nan is outside [0, 1000] 1/(m s)"},
      {"controller.kff_out[0]", [](ControllerConfig& c) { c.kff_out[0] = 2000.0; }, "2000 is outside [0, 1000] s/m"},
      {"controller.kff_in[2]", [](ControllerConfig& c) { c.kff_in[2] = INFINITY; }, "inf is outside"},
      {"controller.integral_band", [](ControllerConfig& c) { c.integral_band = 0.0; }, "0 is outside (0, 1] m"},
      {"controller.integral_limit", [](ControllerConfig& c) { c.integral_limit = 1.5; }, "1.5 is outside [0, 1]"},
      {"controller.integral_deadzone", [](ControllerConfig& c) { c.integral_deadzone = 0.1; },
       "0.1 is outside [0, 0.01] m"},
      {"controller.k_pl", [](ControllerConfig& c) { c.k_pl = -0.02; }, "-0.02 is outside [0, 1] 1/bar"},
      {"controller.transition", [](ControllerConfig& c) { c.SetTransition(0.0); }, "0 is outside (0, 0.1]"},
      {"controller.deadband[2].transition", [](ControllerConfig& c) { c.deadband[2].transition = 0.2; },
       "0.2 is outside"},
      {"controller.deadband[1].out", [](ControllerConfig& c) { c.deadband[1].out = -0.1; },
       "-0.1 is outside [0, 0.99]"},
      {"controller.deadband[0].in", [](ControllerConfig& c) { c.deadband[0].in = 0.22; }, "0.22 is outside [-0.99, 0]"},
      {"controller.deadband_scale", [](ControllerConfig& c) { c.deadband_scale = 2.0; }, "2 is outside [0.5, 1.5]"},
      {"controller.main_area_ratio", [](ControllerConfig& c) { c.main_area_ratio = 0.0; }, "0 is outside (0, 1]"},
      {"controller.u_comp_limit", [](ControllerConfig& c) { c.u_comp_limit = 1.01; }, "1.01 is outside [0, 1]"},
      {"controller.reference_change_limit", [](ControllerConfig& c) { c.reference_change_limit = 1.0; }, "[0, 0.5] m"},
      {"controller.payload_filter", [](ControllerConfig& c) { c.payload_filter_s = 0.0; }, "0 is outside (0, 100] s"},
      {"controller.payload_quiet_band", [](ControllerConfig& c) { c.payload_quiet_band = -1.0; }, "[0, 1000] bar"},
      {"controller.payload_rate", [](ControllerConfig& c) { c.payload_rate = 101.0; }, "[0, 100] 1/s"},
      {"controller.static_fade_in_s", [](ControllerConfig& c) { c.static_fade_in_s = -2.0; }, "[0, 600] s"},
      {"controller.stiffness_window", [](ControllerConfig& c) { c.stiffness.window_s = 0.0; },
       "0 is outside (0, 600] s"},
      {"controller.stiffness_reference_ratio", [](ControllerConfig& c) { c.stiffness.reference_ratio = NAN; },
       "(0.5, 2]"},
      {"controller.stiffness_static_share", [](ControllerConfig& c) { c.stiffness.static_share = 0.0; },
       "0 is outside (0, 1]"},
      {"controller.stiffness_structure_mass", [](ControllerConfig& c) { c.stiffness.structure_mass_kg = -1.0; },
       "[0, 100000] kg"},
      {"controller.identification.min_ratio", [](ControllerConfig& c) { c.identification.min_ratio = 0.0; }, "(0, 1]"},
      {"controller.identification.max_ratio", [](ControllerConfig& c) { c.identification.max_ratio = 0.9; }, "[1, 10]"},
      {"controller.identification.min_amplitude_bar",
       [](ControllerConfig& c) { c.identification.min_amplitude_bar = 0; }, "(0, 1000] bar"},
      {"controller.identification.quality", [](ControllerConfig& c) { c.identification.quality = 0.1; }, "[0.5, 100]"},
      {"controller.identification.period_tolerance", [](ControllerConfig& c) { c.identification.period_tolerance = 0; },
       "(0, 1]"},
      {"controller.identification.max_damping_ratio",
       [](ControllerConfig& c) { c.identification.max_damping_ratio = 2; }, "(0, 1]"},
      {"controller.identification.gain", [](ControllerConfig& c) { c.identification.gain = 0.0; }, "(0, 1]"},
  };
  for (const Case& k : cases) {
    ControllerConfig c;
    k.bad(c);
    const auto [what, key] = ErrorOf(c);
    EXPECT_EQ(key, k.key) << what;
    EXPECT_EQ(what.rfind(std::string(k.key) + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(k.message), std::string::npos) << what;
  }
}

TEST(ControllerConfigValidate, TheControllerRefusesAnInvalidConfiguration) {
  ControllerConfig c;
  c.k_pl = 5.0;
  try {
    DeflectionController ctrl(c, nullptr);
    ADD_FAILURE() << "a controller was built with k_pl 5";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "controller.k_pl");
    EXPECT_EQ(std::string(e.what()), "controller.k_pl: 5 is outside [0, 1] 1/bar");
  }
}

}  // namespace
}  // namespace crane::controller
