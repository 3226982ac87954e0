// Scenario files: strict validation (file, line and key in every error), the
// resolved form read back to the same run, command-line overrides through the key table.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <string>
#include <vector>

#include "scenario/keys.h"
#include "scenario/scenario.h"
#include "tests/scenario_test_data.h"
#include "tests/test_files.h"

namespace crane::scenario {
using test::Dir;
using test::kGood;
using test::Write;
namespace {

std::string ErrorOf(const std::string& path) {
  try {
    LoadScenario(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, GoodFileRoundTripsThroughItsResolvedForm) {
  const std::string d = Dir("scenario_good");
  const Scenario a = LoadScenario(Write(d, "a.yaml", kGood));
  EXPECT_EQ(a.run.name, "test");
  EXPECT_EQ(a.run.duration, 12.0);
  ASSERT_EQ(a.run.impulses.size(), 1u);
  EXPECT_EQ(a.run.impulses[0].force, 4000.0);
  EXPECT_FALSE(a.run.controller.position_control);
  EXPECT_EQ(a.run.plugin_overrides.at("telescope").at("bulk_liquid"), 1.5e9);
  EXPECT_EQ(*a.run.overrides.flex_damping, 2.5e4);
  const Scenario b = LoadScenario(Write(d, "b.yaml", ScenarioYaml(a)));
  EXPECT_EQ(ScenarioYaml(a), ScenarioYaml(b));
}

// The robust loops' keys (docs/controller.md, "Robustness") are read, written back and checked.
TEST(Scenario, RobustLoopKeysRoundTripAndAreChecked) {
  const std::string d = Dir("scenario_robust");
  std::string text = kGood;
  const std::string at = "  dynamic_compensation: true\n";
  text.replace(text.find(at), at.size(), at + "  ki: [15, 20, 2]\n  integral_deadzone: 2e-5\n  deadband_scale: 0.9\n");
  const Scenario a = LoadScenario(Write(d, "a.yaml", text));
  EXPECT_EQ(a.run.controller.ki[1], 20.0);
  EXPECT_EQ(a.run.controller.integral_deadzone, 2e-5);
  EXPECT_EQ(a.run.controller.deadband_scale, 0.9);
  const Scenario b = LoadScenario(Write(d, "b.yaml", ScenarioYaml(a)));
  EXPECT_EQ(ScenarioYaml(a), ScenarioYaml(b));
  EXPECT_EQ(b.run.controller.deadband_scale, 0.9);
  const std::pair<std::string, std::string> bad[] = {
      {"  deadband_scale: 0.9", ":13: controller.deadband_scale: 2 is outside [0.5, 1.5]"},
      {"  integral_deadzone: 2e-5", ":12: controller.integral_deadzone: -1 is outside [0, 0.01] m"},
  };
  for (const auto& [line, expect] : bad) {
    std::string t = text;
    const std::string key = line.substr(0, line.find(':') + 1);
    t.replace(t.find(line), line.size(), key + (key.find("deadband") != std::string::npos ? " 2" : " -1"));
    const std::string e = ErrorOf(Write(d, "bad.yaml", t));
    EXPECT_NE(e.find(expect), std::string::npos) << "expected '" << expect << "' in: " << e;
  }
}

TEST(Scenario, SensorsAndPlantImperfectionsRoundTrip) {
  const std::string d = Dir("scenario_sensors");
  const std::string text = std::string(kGood) +
                           "  deadband_scale: 1.2\n"
                           "  cylinder_friction: 3000\n"
                           "sensors:\n"
                           "  position_noise: 2.5e-6\n"
                           "  position_bias: [4e-5, -4e-5, 0]\n"
                           "  pressure_noise: 4e4\n"
                           "  pressure_resolution: 1e4\n"
                           "  delay: 0.002\n"
                           "  seed: 17\n";
  const Scenario a = LoadScenario(Write(d, "a.yaml", text));
  EXPECT_EQ(a.run.sensors.position_noise, 2.5e-6);
  EXPECT_EQ(a.run.sensors.position_bias[1], -4e-5);
  EXPECT_EQ(a.run.sensors.pressure_resolution, 1e4);
  EXPECT_EQ(a.run.sensors.position_resolution, 0.0) << "left out: the default";
  EXPECT_EQ(a.run.sensors.delay, 0.002);
  EXPECT_EQ(a.run.sensors.seed, 17u);
  EXPECT_EQ(a.run.plugin_overrides.at("telescope").at("deadband_scale"), 1.2);
  EXPECT_EQ(a.run.plugin_overrides.at("knuckle").at("coulomb"), 3000.0);
  EXPECT_EQ(a.run.plugin_overrides.at("telescope").count("coulomb"), 0u)
      << "the stages' friction is telescope_friction";
  const Scenario b = LoadScenario(Write(d, "b.yaml", ScenarioYaml(a)));
  EXPECT_EQ(ScenarioYaml(a), ScenarioYaml(b));
  EXPECT_EQ(b.run.sensors.seed, 17u);
  EXPECT_EQ(b.run.plugin_overrides.at("main").at("deadband_scale"), 1.2);
  // Bad values name the file, the line and the key.
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {"  delay: 0.002", "  delay: 1", ":21: sensors.delay: 1 is outside [0, 0.2] s"},
      {"  seed: 17", "  seed: 1.5", ":22: sensors.seed: 1.5 is not a whole number"},
      {"  position_bias: [4e-5, -4e-5, 0]", "  position_bias: 4e-5",
       ":18: sensors.position_bias: expected a list of 3"},
      {"  deadband_scale: 1.2", "  deadband_scale: 3", ":14: model_overrides.deadband_scale: 3 is outside [0, 2.5]"},
      {"  seed: 17", "  seed: 17\n  drift: 1", ":23: sensors.drift: unknown key"},
  };
  int n = 0;
  for (const auto& k : cases) {
    std::string t = text;
    t.replace(t.find(k.from), k.from.size(), k.to);
    const std::string e = ErrorOf(Write(d, fmt::format("bad{}.yaml", n++), t));
    EXPECT_NE(e.find(k.expect), std::string::npos) << "expected '" << k.expect << "' in: " << e;
  }
}

// sensors.pressure_bias: one number for all six transducers, or each its own (0 where left out).
TEST(Scenario, PressureBiasIsOneNumberOrOnePerTransducer) {
  const std::string d = Dir("scenario_pressure_bias");
  const Scenario all = LoadScenario(Write(d, "all.yaml", std::string(kGood) + "sensors:\n  pressure_bias: 2e5\n"));
  EXPECT_EQ(all.run.sensors.pressure_bias.a, (std::array<double, 3>{2e5, 2e5, 2e5}));
  EXPECT_EQ(all.run.sensors.pressure_bias.b, (std::array<double, 3>{2e5, 2e5, 2e5}));
  const std::string each = std::string(kGood) +
                           "sensors:\n  pressure_bias:\n    main_a: 1.5e5\n    main_b: -2e5\n    telescope_b: 3e4\n";
  const Scenario e = LoadScenario(Write(d, "each.yaml", each));
  EXPECT_EQ(e.run.sensors.pressure_bias.a, (std::array<double, 3>{1.5e5, 0, 0}));
  EXPECT_EQ(e.run.sensors.pressure_bias.b, (std::array<double, 3>{-2e5, 0, 3e4}));
  const Scenario back = LoadScenario(Write(d, "back.yaml", ScenarioYaml(e)));
  EXPECT_EQ(back.run.sensors.pressure_bias, e.run.sensors.pressure_bias);
  std::string bad = each;
  bad.replace(bad.find("main_b"), 6, "main_c");
  std::string msg = ErrorOf(Write(d, "bad.yaml", bad));
  EXPECT_NE(msg.find(":17: sensors.pressure_bias.main_c: unknown key"), std::string::npos) << msg;
  bad = each;
  bad.replace(bad.find("-2e5"), 4, "-9e6");
  msg = ErrorOf(Write(d, "bad2.yaml", bad));
  EXPECT_NE(msg.find(":17: sensors.pressure_bias.main_b: -9000000 is outside [-5000000, 5000000] Pa"),
            std::string::npos)
      << msg;
}

// A command line's override takes the scenario file's path: the same table, the same checks.
TEST(Scenario, ApplyOverrideUsesTheTable) {
  RunSpec r;
  scenario::ApplyOverride(r, "bulk_modulus", {1.25e9});
  for (const char* i : {"main", "knuckle", "telescope"})
    EXPECT_EQ(r.plugin_overrides.at(i).at("bulk_liquid"), 1.25e9) << i;
  scenario::ApplyOverride(r, "flex_stiffness", {1.2832e6});
  EXPECT_EQ(*r.overrides.flex_stiffness, 1.2832e6);
  auto error = [&](const std::string& key, const std::vector<double>& v) {
    try {
      scenario::ApplyOverride(r, key, v);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("bulk", {1e9}).find("model_overrides.bulk: unknown key (known here: bulk_modulus, cylinder_friction"),
            std::string::npos) << "the file reader's list";
  EXPECT_EQ(error("flex_stiffness", {0.0}), "model_overrides.flex_stiffness: 0 is outside (0, 1000000000] N m/rad");
  EXPECT_EQ(error("valve_flow", {1e-3}), "model_overrides.valve_flow: expected 3 number(s), found 1");
}

TEST(Scenario, EachKindOfBadFileNamesFileLineAndKey) {
  const std::string d = Dir("scenario_bad");
  const std::string good = kGood;
  struct Case {
    std::string text, expect;
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  const Case cases[] = {
      {good + "colour: red\n", ":14: colour: unknown key"},
      {with("  bulk_modulus: 1.5e9", "  bulk_modulus: 1.5e12"),
       ":12: model_overrides.bulk_modulus: 1500000000000 is outside [10000000, 5000000000] Pa"},
      {with("  dynamic_compensation: true\n", "  dynamic_compensation: true\n  kpp: 3\n"),
       ":11: controller.kpp: unknown key"},
      {with("payload: 581", "payload: heavy"), ":2: payload: expected a number, found 'heavy'"},
      {with("payload: 581", "payload: -5"), ":2: payload: -5 is outside [0, 5000] kg"},
      {with("name: test\n", ""), ":1: name: missing (required)"},
      {with("path:\n  from: [0.395, 0.6151, 3.288]\n", ""), "path: missing (required)"},
      {with("[0.395, 0.6151, 3.288]", "[0.395, 0.6151]"), ":5: path.from: expected a list of 3 numbers"},
      {with("[0.395, 0.6151, 3.288]", "[1.38, 0.6151, 3.288]"), ":5: path.from: x_m = 1.38"},
      {with("position_control: false", "position_control: maybe"),
       ":9: controller.position_control: expected true or false"},
      {with("  - {time: 2, duration: 0.1, force: 4000}\n", "  force: 4000\n"), ":7: impulses: expected a list"},
      {with("  - {time: 2, duration: 0.1, force: 4000}\n",
            "  - {time: 2, duration: 0.1, force: 4000}\n  - {time: 1, force: 10}\n"),
       ":8: impulses[1].time: impulses must be in time order"},
      {with("  dynamic_compensation: true\n", "  dynamic_compensation: true\n  preset: fancy\n"),
       "controller.preset: 'fancy' is not a preset (recommended, paper)"},
      {with("duration: 12", "duration: 0"), ":3: duration: 0 is outside (0, 36000] s"},
      {with("name: test", "name: two words"), ":1: name: 'two words' must be a non-empty word"},
      {with("path:\n", "path: [\n"), "not valid YAML"},
      {with("  - {time: 2, duration: 0.1, force: 4000}", "  - {time: 2, duration: 0.1, force: 4000, colour: 1}"),
       ":7: impulses[0].colour: unknown key"},
      {with("payload: 581", "payload: 581\npayload: 300"), ":3: payload: given twice"},
      {with("payload: 581", "payload: ~"), ":2: payload: has no value"},
      // An override key the table (scenario/keys.h) does not have.
      {with("  flex_damping: 2.5e4\n", "  flex_damping: 2.5e4\n  oil_colour: 3\n"),
       ":14: model_overrides.oil_colour: unknown key (known here: bulk_modulus, cylinder_friction"},
      {with("  bulk_modulus: 1.5e9", "  bulk_modulus: 1.5e9abc"),
       ":12: model_overrides.bulk_modulus: expected a number, found '1.5e9abc'"},
  };
  int n = 0;
  for (const auto& k : cases) {
    const std::string path = Write(d, fmt::format("bad{}.yaml", n++), k.text);
    const std::string e = ErrorOf(path);
    EXPECT_NE(e.find(path), std::string::npos) << e;
    EXPECT_NE(e.find(k.expect), std::string::npos) << "expected '" << k.expect << "' in: " << e;
  }
  EXPECT_GE(n, 10);
}

}  // namespace
}  // namespace crane::scenario
