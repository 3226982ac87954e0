// ScenarioYaml: the fully resolved scenario written back as YAML (every key
// with its value), which LoadScenario reads back to the same run.
#include <yaml-cpp/yaml.h>

#include <string>

#include "scenario/override_keys.h"
#include "scenario/scenario.h"

namespace crane::scenario {

namespace {
constexpr const char* kCylinders[3] = {"main", "knuckle", "telescope"};
}  // namespace

std::string ScenarioYaml(const Scenario& s) {
  const RunSpec& r = s.run;
  const auto& c = r.controller;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  auto triple = [&](const std::array<double, 3>& v) {
    e << YAML::Flow << YAML::BeginSeq << v[0] << v[1] << v[2] << YAML::EndSeq;
  };
  e << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << r.name;
  e << YAML::Key << "duration" << YAML::Value << r.duration;
  e << YAML::Key << "payload" << YAML::Value << r.payload_kg;
  e << YAML::Key << "model" << YAML::Value << (s.model_path.empty() ? "default" : s.model_path);
  e << YAML::Key << "weights" << YAML::Value << (s.weights_path.empty() ? "default" : s.weights_path);
  e << YAML::Key << "path" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "from" << YAML::Value;
  triple({r.from.x_m, r.from.x_k, r.from.x_t});
  e << YAML::Key << "to" << YAML::Value;
  triple({r.to.x_m, r.to.x_k, r.to.x_t});
  e << YAML::Key << "start" << YAML::Value << r.path_start;
  e << YAML::Key << "duration" << YAML::Value << r.path_duration;
  e << YAML::Key << "speed_fraction" << YAML::Value << r.speed_fraction;
  e << YAML::EndMap;
  e << YAML::Key << "impulses" << YAML::Value << YAML::BeginSeq;
  for (const auto& i : r.impulses) {
    e << YAML::Flow << YAML::BeginMap << YAML::Key << "time" << YAML::Value << i.time << YAML::Key << "duration"
      << YAML::Value << i.duration << YAML::Key << "force" << YAML::Value << i.force << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "controller" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "position_control" << YAML::Value << c.position_control;
  e << YAML::Key << "static_compensation" << YAML::Value << c.static_compensation;
  e << YAML::Key << "dynamic_compensation" << YAML::Value << c.dynamic_compensation;
  e << YAML::Key << "payload_adaptation" << YAML::Value << c.payload_adaptation;
  e << YAML::Key << "deadband_compensation" << YAML::Value << c.deadband_compensation;
  e << YAML::Key << "kp" << YAML::Value;
  triple(c.kp);
  e << YAML::Key << "ki" << YAML::Value;
  triple(c.ki);
  e << YAML::Key << "integral_band" << YAML::Value << c.integral_band;
  e << YAML::Key << "integral_limit" << YAML::Value << c.integral_limit;
  e << YAML::Key << "integral_deadzone" << YAML::Value << c.integral_deadzone;
  e << YAML::Key << "kff_out" << YAML::Value;
  triple(c.kff_out);
  e << YAML::Key << "kff_in" << YAML::Value;
  triple(c.kff_in);
  e << YAML::Key << "k_pl" << YAML::Value << c.k_pl;
  e << YAML::Key << "transition" << YAML::Value << c.deadband[0].transition;
  e << YAML::Key << "deadband_scale" << YAML::Value << c.deadband_scale;
  e << YAML::Key << "u_comp_limit" << YAML::Value << c.u_comp_limit;
  e << YAML::Key << "reference_change_limit" << YAML::Value << c.reference_change_limit;
  e << YAML::Key << "payload_filter" << YAML::Value << c.payload_filter_s;
  e << YAML::Key << "payload_quiet_band" << YAML::Value << c.payload_quiet_band;
  e << YAML::Key << "payload_rate" << YAML::Value << c.payload_rate;
  e << YAML::Key << "payload_notch" << YAML::Value << c.payload_notch;
  e << YAML::Key << "frequency_identification" << YAML::Value << c.frequency_identification;
  e << YAML::Key << "dynamic_pressure_model" << YAML::Value << c.dynamic_pressure_model;
  e << YAML::Key << "integral_in_slow_motion" << YAML::Value << c.integral_in_slow_motion;
  e << YAML::EndMap;
  e << YAML::Key << "model_overrides" << YAML::Value << YAML::BeginMap;
  for (const auto& k : OverrideKeys()) {  // the reader's table (scenario/override_keys.h)
    const auto v = GetOverride(r, k);
    if (!v) continue;
    e << YAML::Key << k.key << YAML::Value;
    if (k.per_cylinder) triple({(*v)[0], (*v)[1], (*v)[2]}); else e << (*v)[0];
  }
  e << YAML::EndMap;
  const auto& sn = r.sensors;
  e << YAML::Key << "sensors" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "position_noise" << YAML::Value << sn.position_noise;
  e << YAML::Key << "position_resolution" << YAML::Value << sn.position_resolution;
  e << YAML::Key << "position_bias" << YAML::Value;
  triple({sn.position_bias[0], sn.position_bias[1], sn.position_bias[2]});
  e << YAML::Key << "pressure_noise" << YAML::Value << sn.pressure_noise;
  e << YAML::Key << "pressure_resolution" << YAML::Value << sn.pressure_resolution;
  e << YAML::Key << "pressure_bias" << YAML::Value << YAML::BeginMap;
  for (int i = 0; i < 3; ++i) {
    e << YAML::Key << std::string(kCylinders[i]) + "_a" << YAML::Value << sn.pressure_bias.a[i];
    e << YAML::Key << std::string(kCylinders[i]) + "_b" << YAML::Value << sn.pressure_bias.b[i];
  }
  e << YAML::EndMap;
  e << YAML::Key << "delay" << YAML::Value << sn.delay;
  e << YAML::Key << "seed" << YAML::Value << sn.seed;
  e << YAML::EndMap;
  e << YAML::Key << "verdict" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "band" << YAML::Value << r.verdict.band;
  e << YAML::Key << "window" << YAML::Value << r.verdict.window;
  e << YAML::Key << "motion_from" << YAML::Value << r.verdict.motion_from;
  e << YAML::EndMap;
  e << YAML::Key << "deploy" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "start_tolerance" << YAML::Value << s.deploy.start_tolerance;
  e << YAML::Key << "tracking_error_limit" << YAML::Value << s.deploy.tracking_error_limit;
  e << YAML::Key << "tracking_error_cycles" << YAML::Value << s.deploy.tracking_error_cycles;
  e << YAML::Key << "position_min" << YAML::Value;
  triple(s.deploy.position_min);
  e << YAML::Key << "position_max" << YAML::Value;
  triple(s.deploy.position_max);
  e << YAML::EndMap;
  e << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

}  // namespace crane::scenario
