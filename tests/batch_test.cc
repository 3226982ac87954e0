// Scenario files, sweeps and batches: strict validation, expansion, shards,
// interruption and resume of a real batch process, determinism.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "studies/batch.h"
#include "tests/test_files.h"
#include "studies/experiments.h"
#include "studies/statistics.h"
#include "scenario/scenario.h"

#include <fmt/format.h>

#include "scenario/keys.h"
#include <sys/wait.h>

namespace crane::sim {
using namespace crane::studies;  // the runs and measurements on the plant
namespace {

namespace fs = std::filesystem;

using test::Dir;
using test::ReadAll;
using test::Write;

const char* kGood =
    "name: test\n"
    "payload: 581\n"
    "duration: 12\n"
    "path:\n"
    "  from: [0.395, 0.6151, 3.288]\n"
    "impulses:\n"
    "  - {time: 2, duration: 0.1, force: 4000}\n"
    "controller:\n"
    "  position_control: false\n"
    "  dynamic_compensation: true\n"
    "model_overrides:\n"
    "  bulk_modulus: 1.5e9\n"
    "  flex_damping: 2.5e4\n";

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
  EXPECT_EQ(a.run.plugin_overrides.at("telescope").count("coulomb"), 0u) << "the stages' friction is telescope_friction";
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
      {"  position_bias: [4e-5, -4e-5, 0]", "  position_bias: 4e-5", ":18: sensors.position_bias: expected a list of 3"},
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
  EXPECT_NE(msg.find(":17: sensors.pressure_bias.main_b: -9000000 is outside [-5000000, 5000000] Pa"), std::string::npos) << msg;
}

// A command line's override takes the scenario file's path: the same table, the same checks.
TEST(Scenario, ApplyOverrideUsesTheTable) {
  RunSpec r;
  scenario::ApplyOverride(r, "bulk_modulus", {1.25e9});
  for (const char* i : {"main", "knuckle", "telescope"}) EXPECT_EQ(r.plugin_overrides.at(i).at("bulk_liquid"), 1.25e9) << i;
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
      {with("  bulk_modulus: 1.5e9", "  bulk_modulus: 1.5e12"), ":12: model_overrides.bulk_modulus: 1500000000000 is outside [10000000, 5000000000] Pa"},
      {with("  dynamic_compensation: true\n", "  dynamic_compensation: true\n  kpp: 3\n"), ":11: controller.kpp: unknown key"},
      {with("payload: 581", "payload: heavy"), ":2: payload: expected a number, found 'heavy'"},
      {with("payload: 581", "payload: -5"), ":2: payload: -5 is outside [0, 5000] kg"},
      {with("name: test\n", ""), ":1: name: missing (required)"},
      {with("path:\n  from: [0.395, 0.6151, 3.288]\n", ""), "path: missing (required)"},
      {with("[0.395, 0.6151, 3.288]", "[0.395, 0.6151]"), ":5: path.from: expected a list of 3 numbers"},
      {with("[0.395, 0.6151, 3.288]", "[1.38, 0.6151, 3.288]"), ":5: path.from: x_m = 1.38"},
      {with("position_control: false", "position_control: maybe"), ":9: controller.position_control: expected true or false"},
      {with("  - {time: 2, duration: 0.1, force: 4000}\n", "  force: 4000\n"), ":7: impulses: expected a list"},
      {with("  - {time: 2, duration: 0.1, force: 4000}\n", "  - {time: 2, duration: 0.1, force: 4000}\n  - {time: 1, force: 10}\n"),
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
      {with("  bulk_modulus: 1.5e9", "  bulk_modulus: 1.5e9abc"), ":12: model_overrides.bulk_modulus: expected a number, found '1.5e9abc'"},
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

TEST(Sweep, ExpandsProductsZipsAndRanges) {
  const std::string d = Dir("sweep_expand");
  Write(d, "base.yaml", kGood);
  const auto s = LoadSweep(Write(d, "s.yaml",
                                 "base: base.yaml\n"
                                 "product:\n"
                                 "  payload: [300, 581]\n"
                                 "  controller.k_pl: {from: 0.0, to: 0.03, step: 0.01}\n"
                                 "zip:\n"
                                 "  duration: [10, 11, 12]\n"
                                 "  path.from: [[0.395, 0.6151, 3.0], [0.395, 0.6151, 3.2], [0.395, 0.6151, 3.4]]\n"));
  ASSERT_EQ(s.cases.size(), 2u * 4u * 3u);
  EXPECT_EQ(s.varied_keys, (std::vector<std::string>{"payload", "controller.k_pl", "duration", "path.from"}));
  // Zip fastest, then the last product key.
  EXPECT_EQ(s.cases[0].scenario.run.duration, 10.0);
  EXPECT_EQ(s.cases[1].scenario.run.duration, 11.0);
  EXPECT_EQ(s.cases[2].scenario.run.from.x_t, 3.4);
  EXPECT_DOUBLE_EQ(s.cases[3].scenario.run.controller.k_pl, 0.01);
  EXPECT_DOUBLE_EQ(s.cases[9].scenario.run.controller.k_pl, 0.03);  // inclusive end
  EXPECT_EQ(s.cases[12].scenario.run.payload_kg, 581.0);
  EXPECT_EQ(s.cases[23].id, "case-0023");
  const auto x = LoadSweep(Write(d, "x.yaml", "base: base.yaml\nproduct:\n  controller.k_pl: {from: 0.0, to: 0.03, step: 0.01, end: exclusive}\n"));
  EXPECT_EQ(x.cases.size(), 3u);
  const auto one = LoadSweep(Write(d, "one.yaml", "base: base.yaml\n"));
  EXPECT_EQ(one.cases.size(), 1u);
}

TEST(Sweep, BadSweepsNameTheirKey) {
  const std::string d = Dir("sweep_bad");
  Write(d, "base.yaml", kGood);
  auto error = [&](const std::string& text) {
    try {
      LoadSweep(Write(d, "s.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("base: base.yaml\nvary: {}\n").find(":2: vary: unknown key"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nzip:\n  payload: [1, 2]\n  duration: [10]\n").find("zip.duration: has 1 values"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  controller.kpp: [1]\n").find(":3: controller.kpp: case-0000"), std::string::npos)
      << error("base: base.yaml\nproduct:\n  controller.kpp: [1]\n");
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: {from: 0, to: 1, step: 0}\n").find("step > 0"), std::string::npos);
  EXPECT_NE(error("base: none.yaml\n").find("cannot read the scenario"), std::string::npos);
  // A bad value is blamed on the sweep's line alone, not on the base file's (issue 22 part 5).
  const std::string negative = error("base: base.yaml\nproduct:\n  payload: [300, -1]\n");
  EXPECT_EQ(negative, d + "/s.yaml:3: payload: case-0001: -1 is outside [0, 5000] kg");
  EXPECT_EQ(negative.find("base.yaml"), std::string::npos) << negative;
  // Found in review: each was a crash, a wrong line or a silent acceptance.
  EXPECT_NE(error("base: base.yaml\nproduct:\n  \"\": [1, 2]\n").find(":3: : not a key path"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct: {}\n").find(":2: product: is empty"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nname: ../x\n").find(":2: name: '../x' must be one word"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload.x: [1]\n").find(":3: payload.x: a part of this key path is not a mapping"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: [300]\n  p: [1]\n").find(":4: p: case-0000"), std::string::npos)
      << "the error is the unknown key's, not payload's";
  EXPECT_NE(error("base: base.yaml\nbase: base.yaml\n").find(":2: base: given twice"), std::string::npos);
  EXPECT_NE(error("").find(":1: (top level)"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: {from: 0, to: 1e300, step: 1e-300}\n").find("more than 100000 values"),
            std::string::npos);
  // Found by fuzz/sweep_fuzz.cc: a base whose name is too long for the OS escaped as std::filesystem_error.
  const std::string long_name(300, 'x');
  EXPECT_NE(error("base: " + long_name + "\n").find(":1: base: cannot read the scenario"), std::string::npos);
  EXPECT_NE(error("base: ../" + long_name + "/s.yaml\n").find(":1: base: cannot read the scenario"), std::string::npos);
  try {
    LoadSweep(d + "/none.yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml: cannot open the sweep file"), std::string::npos) << e.what();
  }
  try {
    LoadSweep(d + "/" + long_name + ".yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the sweep file"), std::string::npos) << e.what();
  }
  try {
    LoadScenario(d + "/" + long_name + ".yaml");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open the scenario file"), std::string::npos) << e.what();
  }
  // Found in review while fuzzing (fuzz/sweep_fuzz.cc checks it): the case count overflowed size_t, and four keys of
  // 65536 values each were a sweep of 2^64 = 0 cases, accepted.
  const std::string big = "{from: 0, to: 65535, step: 1}";
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: " + big + "\n  duration: " + big + "\n  path.start: " + big +
                  "\n  controller.k_pl: " + big + "\n").find("1.8446744073709552e+19 cases, more than 100000"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: [1, 2, 3]\n  duration: " + big + "\n").find(":1: (top level): 196608 cases"),
            std::string::npos);
}

// `set:` fixes keys for every case over the base's; a fixed key is not varied, and an error in it
// names the sweep's line.
TEST(Sweep, SetFixesKeysForEveryCase) {
  const std::string d = Dir("sweep_set");
  Write(d, "base.yaml", kGood);
  const auto s = LoadSweep(Write(d, "s.yaml",
                                 "base: base.yaml\n"
                                 "set:\n"
                                 "  controller.dynamic_compensation: false\n"
                                 "  path.to: [0.40, 0.6151, 3.1]\n"
                                 "product:\n"
                                 "  payload: [300, 581]\n"));
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.varied_keys, std::vector<std::string>{"payload"});
  for (const auto& c : s.cases) {
    EXPECT_FALSE(c.scenario.run.controller.dynamic_compensation) << c.id;
    EXPECT_EQ(c.scenario.run.to.x_t, 3.1) << c.id;
    EXPECT_EQ(c.varied.size(), 1u) << c.id;
  }
  EXPECT_EQ(s.cases[1].scenario.run.payload_kg, 581.0);
  EXPECT_TRUE(LoadScenario(d + "/base.yaml").run.controller.dynamic_compensation) << "the base is not changed";
  const auto alone = LoadSweep(Write(d, "alone.yaml", "base: base.yaml\nset:\n  payload: 100\n"));
  ASSERT_EQ(alone.cases.size(), 1u);
  EXPECT_EQ(alone.cases[0].scenario.run.payload_kg, 100.0);
  auto error = [&](const std::string& text) {
    try {
      LoadSweep(Write(d, "bad.yaml", text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string bad = d + "/bad.yaml";
  EXPECT_NE(error("base: base.yaml\nset:\n  payload: -1\n").find(bad + ":3: set.payload: case-0000"), std::string::npos)
      << error("base: base.yaml\nset:\n  payload: -1\n");
  EXPECT_NE(error("base: base.yaml\nset:\n  controller.kpp: 1\n").find(":3: set.controller.kpp: case-0000"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset:\n  payload: 300\nproduct:\n  payload: [1, 2]\n").find(":5: payload: varied and fixed by set: (line 3)"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset: [payload]\n").find(":2: set: expected a mapping"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset:\n  payload.x: 1\n").find(":3: set.payload.x: a part of this key path is not a mapping"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nfix: {}\n").find("unknown key (base, name, set, product, zip, random, spec)"), std::string::npos);
}

// The random block: each draw crossed with every product x zip case, the same draws for each.
TEST(Sweep, RandomDrawsAreCrossedWithProductAndZip) {
  const std::string d = Dir("sweep_random");
  Write(d, "base.yaml", kGood);
  const auto s = LoadSweep(Write(d, "s.yaml",
                                 "base: base.yaml\n"
                                 "product:\n"
                                 "  payload: [300, 581]\n"
                                 "zip:\n"
                                 "  duration: [10, 11]\n"
                                 "random:\n"
                                 "  count: 3\n"
                                 "  seed: 42\n"
                                 "  keys:\n"
                                 "    model_overrides.flex_damping: {normal: [2.5e4, 2e3]}\n"
                                 "    controller.k_pl: {uniform: [0.01, 0.03]}\n"));
  ASSERT_EQ(s.cases.size(), 2u * 2u * 3u);
  EXPECT_EQ(s.varied_keys, (std::vector<std::string>{"payload", "duration", "model_overrides.flex_damping", "controller.k_pl"}));
  ASSERT_TRUE(s.seed.has_value());
  EXPECT_EQ(*s.seed, 42u);
  for (size_t c = 0; c < s.cases.size(); ++c) {
    const auto& sc = s.cases[c];
    const auto& run = sc.scenario.run;
    // The draw fastest, then the zip's row, then the product.
    EXPECT_EQ(run.payload_kg, c < 6 ? 300.0 : 581.0) << sc.id;
    EXPECT_EQ(run.duration, (c / 3) % 2 ? 11.0 : 10.0) << sc.id;
    // The draws of case c are draw c % 3's, whatever the product and zip.
    EXPECT_EQ(sc.varied[2], s.cases[c % 3].varied[2]) << sc.id;
    EXPECT_EQ(sc.varied[3], s.cases[c % 3].varied[3]) << sc.id;
    // What the case records is what it runs.
    EXPECT_EQ(*run.overrides.flex_damping, std::stod(sc.varied[2].second)) << sc.id;
    EXPECT_EQ(run.controller.k_pl, std::stod(sc.varied[3].second)) << sc.id;
    EXPECT_GE(run.controller.k_pl, 0.01);
    EXPECT_LE(run.controller.k_pl, 0.03);
  }
  EXPECT_NE(s.cases[0].varied[2], s.cases[1].varied[2]);
  EXPECT_NE(s.cases[1].varied[3], s.cases[2].varied[3]);
  // Without a random block nothing changes: no seed, the zip fastest.
  EXPECT_FALSE(LoadSweep(Write(d, "p.yaml", "base: base.yaml\nproduct:\n  payload: [300, 581]\n")).seed.has_value());
}

// Draw r of key K is a function of (seed, K, r): the first draws against tests' own
// reimplementation of docs/scenario.md's generator (SplitMix64 words, 53-bit uniforms,
// Box-Muller), and independent of the other keys, the product and the zip.
TEST(Sweep, RandomDrawsDependOnSeedKeyAndDrawOnly) {
  const std::string d = Dir("sweep_random_seed");
  Write(d, "base.yaml", kGood);
  auto sweep = [&](const std::string& seed, const std::string& extra) {
    return LoadSweep(Write(d, "s.yaml", "base: base.yaml\n" + extra + "random:\n  count: 3\n  seed: " + seed +
                                            "\n  keys:\n    payload: {uniform: [300, 700]}\n"
                                            "    model_overrides.flex_damping: {normal: [2.5e4, 2e3]}\n"));
  };
  const auto a = sweep("42", "");
  ASSERT_EQ(a.cases.size(), 3u);
  // Python: the same words, '%.12g' of the values. The case runs the draw itself (no text
  // between: the shown value is its shortest form and reads back to it), not its 12 digits.
  const char* payload[] = {"420.102609948", "397.408483175", "310.227256268"};
  const char* damping[] = {"22297.2028632", "24049.0833985", "24416.5738657"};
  for (int r = 0; r < 3; ++r) {
    const double p = std::stod(a.cases[r].varied[0].second), c = std::stod(a.cases[r].varied[1].second);
    EXPECT_EQ(fmt::format("{:.12g}", p), payload[r]) << r;
    EXPECT_EQ(fmt::format("{:.12g}", c), damping[r]) << r;
    EXPECT_EQ(a.cases[r].scenario.run.payload_kg, p) << r;
    EXPECT_EQ(*a.cases[r].scenario.run.overrides.flex_damping, c) << r;
    EXPECT_NE(p, std::stod(payload[r])) << r << ": the draw is not its 12 digits";
    EXPECT_NE(c, std::stod(damping[r])) << r;
  }
  const auto same = sweep("42", "");
  const auto crossed = sweep("42", "product:\n  duration: [10, 11]\n");
  ASSERT_EQ(crossed.cases.size(), 6u);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(same.cases[c].varied, a.cases[c].varied);
    EXPECT_EQ(ScenarioYaml(same.cases[c].scenario), ScenarioYaml(a.cases[c].scenario));
    EXPECT_EQ(crossed.cases[3 + c].varied[1], a.cases[c].varied[0]);
  }
  const auto other = sweep("43", "");
  for (int c = 0; c < 3; ++c) {
    EXPECT_NE(other.cases[c].varied[0].second, a.cases[c].varied[0].second) << c;
    EXPECT_NE(other.cases[c].varied[1].second, a.cases[c].varied[1].second) << c;
  }
  // One key fewer: the other's draws are unchanged.
  const auto alone = LoadSweep(Write(d, "alone.yaml", "base: base.yaml\nrandom:\n  count: 3\n  seed: 42\n  keys:\n"
                                                      "    payload: {uniform: [300, 700]}\n"));
  for (int c = 0; c < 3; ++c) EXPECT_EQ(alone.cases[c].varied[0], a.cases[c].varied[0]);
  // The largest seed is a seed.
  EXPECT_NO_THROW(sweep("18446744073709551615", ""));
}

// 2000 draws of each: the uniform's within [a, b] and their moments within four standard errors
// (fixed seed: the same values every run).
TEST(Sweep, RandomUniformAndNormalDrawsHaveTheirMoments) {
  const std::string d = Dir("sweep_random_moments");
  Write(d, "base.yaml", kGood);
  const int n = 2000;
  const auto s = LoadSweep(Write(d, "s.yaml", fmt::format("base: base.yaml\nrandom:\n  count: {}\n  seed: 7\n  keys:\n"
                                                          "    payload: {{uniform: [300, 700]}}\n"
                                                          "    controller.k_pl: {{normal: [0.5, 0.1]}}\n",
                                                          n)));
  ASSERT_EQ(s.cases.size(), static_cast<size_t>(n));
  std::vector<double> u, g;
  for (const auto& c : s.cases) {
    u.push_back(c.scenario.run.payload_kg);
    g.push_back(c.scenario.run.controller.k_pl);
  }
  auto mean = [](const std::vector<double>& x) {
    double m = 0;
    for (double v : x) m += v;
    return m / x.size();
  };
  auto sd = [&](const std::vector<double>& x) {
    const double m = mean(x);
    double s2 = 0;
    for (double v : x) s2 += (v - m) * (v - m);
    return std::sqrt(s2 / (x.size() - 1));
  };
  for (double v : u) {
    EXPECT_GE(v, 300.0);
    EXPECT_LE(v, 700.0);
  }
  // Uniform on [300, 700]: mean 500, sd 400 / sqrt(12) = 115.47.
  const double usd = 400 / std::sqrt(12.0);
  EXPECT_NEAR(mean(u), 500, 4 * usd / std::sqrt(n));
  EXPECT_NEAR(sd(u), usd, 4 * usd * std::sqrt(0.2 / n));  // a uniform's sample sd has sd sqrt((mu4 - sd^4) / (4 sd^2 n))
  // Each tenth of [300, 700] holds 200 +- 4 sqrt(200 * 0.9).
  std::vector<int> tenth(10, 0);
  for (double v : u) ++tenth[std::min(9, static_cast<int>((v - 300) / 40))];
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(tenth[k], 200, 4 * std::sqrt(200 * 0.9)) << "tenth " << k;
  // Normal(0.5, 0.1): mean, sd, and the share within one sd (0.6827).
  EXPECT_NEAR(mean(g), 0.5, 4 * 0.1 / std::sqrt(n));
  EXPECT_NEAR(sd(g), 0.1, 4 * 0.1 / std::sqrt(2.0 * n));
  int within = 0;
  for (double v : g) within += std::abs(v - 0.5) <= 0.1;
  EXPECT_NEAR(within / double(n), 0.6827, 4 * std::sqrt(0.6827 * 0.3173 / n));
  const auto st = Describe(g);
  std::printf("[ figures  ] %d draws: uniform [300, 700] mean %.2f sd %.2f; normal (0.5, 0.1) mean %.5f sd %.5f, "
              "p5 %.4f median %.4f p95 %.4f (expected 0.3355, 0.5, 0.6645)\n",
              n, mean(u), sd(u), mean(g), sd(g), st.p5, st.median, st.p95);
}

// Every shipped sweep loads; the three robustness studies are 200 cranes each, the same cranes
// case by case, and the two static ones differ only in the controller (docs/controller.md).
TEST(Sweep, ShippedSweepsLoadAndTheRobustnessStudiesShareTheirCranes) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(fs::path(CRANE_SOURCE_DIR) / "sweeps")) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(LoadSweep(f.path().string())) << f.path();
    ++n;
  }
  EXPECT_GE(n, 5);
  const std::string dir = std::string(CRANE_SOURCE_DIR) + "/sweeps/";
  const auto rec = LoadSweep(dir + "robustness.yaml"), paper = LoadSweep(dir + "robustness-paper.yaml"),
             dyn = LoadSweep(dir + "robustness-dynamic.yaml");
  ASSERT_EQ(rec.cases.size(), 200u);
  ASSERT_EQ(paper.cases.size(), 200u);
  ASSERT_EQ(dyn.cases.size(), 200u);
  // The same cranes (the imperfection set's keys); the payload drawn in the recommended and the
  // dynamic study alike, the paper's study at its 581 kg.
  for (size_t i = 0; i < rec.cases.size(); ++i) {
    auto without_payload = rec.cases[i].varied;
    ASSERT_EQ(without_payload.back().first, "payload");
    without_payload.pop_back();
    EXPECT_EQ(without_payload, paper.cases[i].varied) << i;
    EXPECT_EQ(rec.cases[i].varied, dyn.cases[i].varied) << i;
    EXPECT_EQ(rec.cases[i].scenario.run.plugin_overrides, paper.cases[i].scenario.run.plugin_overrides) << i;
    EXPECT_EQ(rec.cases[i].scenario.run.sensors.pressure_bias, paper.cases[i].scenario.run.sensors.pressure_bias) << i;
    EXPECT_EQ(paper.cases[i].scenario.run.payload_kg, 581.0);
    const double payload = rec.cases[i].scenario.run.payload_kg;
    EXPECT_TRUE(payload >= 290.0 && payload <= 581.0) << payload;
    // Independent transducers: main's two offsets are not one number.
    const auto& pb = rec.cases[i].scenario.run.sensors.pressure_bias;
    EXPECT_NE(pb.a[0], pb.b[0]) << i;
  }
  const auto& r = rec.cases[0].scenario.run.controller;
  const auto& p = paper.cases[0].scenario.run.controller;
  EXPECT_EQ(p.ki, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(p.deadband[0].transition, 0.01);
  EXPECT_FALSE(p.payload_adaptation);
  EXPECT_EQ(r.ki, controller::ControllerConfig{}.ki) << "the recommended study runs the controller's defaults";
  EXPECT_EQ(r.ki, (std::array<double, 3>{15, 20, 0.5}));
  EXPECT_EQ(r.deadband[0].transition, 0.01);
  EXPECT_TRUE(r.payload_adaptation);
}

// A whole-number key (a sensor seed) takes integer draws: every value of [a, b] about equally often,
// none outside, each written as digits that the scenario's whole-number check accepts.
TEST(Sweep, RandomIntegerDrawsCoverTheirRangeEvenly) {
  const std::string d = Dir("sweep_random_integer");
  Write(d, "base.yaml", kGood);
  const int n = 1000;
  const auto s = LoadSweep(Write(d, "s.yaml", fmt::format("base: base.yaml\nrandom:\n  count: {}\n  seed: 3\n  keys:\n"
                                                          "    sensors.seed: {{integer: [5, 14]}}\n",
                                                          n)));
  ASSERT_EQ(s.cases.size(), static_cast<size_t>(n));
  std::vector<int> seen(10, 0);
  for (const auto& c : s.cases) {
    const auto v = c.scenario.run.sensors.seed;
    ASSERT_GE(v, 5u);
    ASSERT_LE(v, 14u);
    ++seen[v - 5];
    EXPECT_EQ(c.varied[0].second, std::to_string(v));
  }
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(seen[k], 100, 4 * std::sqrt(100 * 0.9)) << "value " << k + 5;
}

TEST(Sweep, BadRandomBlocksNameFileLineAndKey) {
  const std::string d = Dir("sweep_random_bad");
  Write(d, "base.yaml", kGood);
  const std::string path = d + "/s.yaml";
  auto error = [&](const std::string& random) {
    try {
      LoadSweep(Write(d, "s.yaml", "base: base.yaml\nrandom:\n" + random));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string keys = "  keys:\n    payload: {uniform: [300, 700]}\n";
  const std::pair<std::string, std::string> cases[] = {
      {"  count: 0\n  seed: 1\n" + keys, ":3: random.count: 0 is outside [1, 100000]"},
      {"  count: 100001\n  seed: 1\n" + keys, ":3: random.count: 100001 is outside [1, 100000]"},
      {"  count: 2.5\n  seed: 1\n" + keys, ":3: random.count: expected a whole number of draws, found '2.5'"},
      {"  count: -3\n  seed: 1\n" + keys, ":3: random.count: expected a whole number of draws, found '-3'"},
      {"  seed: 1\n" + keys, ":3: random.count: missing"},
      {"  count: 2\n" + keys, ":3: random.seed: missing"},
      {"  count: 2\n  seed: -1\n" + keys, ":4: random.seed: expected a whole number in [0, 2^64 - 1], found '-1'"},
      {"  count: 2\n  seed: 18446744073709551616\n" + keys, ":4: random.seed: expected a whole number"},
      {"  count: 2\n  seed: [1]\n" + keys, ":4: random.seed: expected a whole number"},
      {"  count: 2\n  seed: 1\n  colour: 3\n" + keys, ":5: random.colour: unknown key (count, seed, keys_from, keys)"},
      {"  count: 2\n  seed: 1\n", ":3: random.keys: missing"},
      {"  count: 2\n  seed: 1\n  keys: {}\n", ":5: random.keys: expected a mapping"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [5, 5]}\n", ":6: random.keys.payload.uniform: needs a < b, found [5, 5]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [7, 5]}\n", ":6: random.keys.payload.uniform: needs a < b"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {normal: [500, -1]}\n", ":6: random.keys.payload.normal: needs sd >= 0, found -1"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {integer: [1.5, 9]}\n", ":6: random.keys.sensors.seed.integer: needs whole numbers 0 <= a <= b <= 2^53, found [1.5, 9]"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {integer: [9, 3]}\n", ":6: random.keys.sensors.seed.integer: needs whole numbers"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {uniform: [1, 9]}\n", ":6: sensors.seed: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [300]}\n", ":6: random.keys.payload.uniform: expected a list of 2 numbers [a, b]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {normal: 5}\n", ":6: random.keys.payload.normal: expected a list of 2 numbers [mean, sd]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [x, 5]}\n", ":6: random.keys.payload.uniform: expected a number, found 'x'"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [.nan, 5]}\n", ":6: random.keys.payload.uniform: expected a number"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {beta: [1, 2]}\n", ":6: random.keys.payload.beta: unknown distribution (uniform, normal, integer)"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [1, 2], normal: [1, 2]}\n", ":6: random.keys.payload: expected {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: [1, 2]\n", ":6: random.keys.payload: expected {uniform"},
      // Keys go the way of product's and zip's: the scenario's own checks, pointed at the sweep's line.
      {"  count: 2\n  seed: 1\n  keys:\n    controller.kpp: {uniform: [1, 2]}\n", ":6: controller.kpp: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [-10, -5]}\n", ":6: payload: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    controller.kp: {uniform: [1, 2]}\n", ":6: controller.kp: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    controller.position_control: {uniform: [0, 1]}\n", ":6: controller.position_control: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    deploy.tracking_error_cycles: {uniform: [10, 20]}\n", ":6: deploy.tracking_error_cycles: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload.x: {uniform: [1, 2]}\n", ":6: payload.x: a part of this key path is not a mapping"},
      {"  count: 2\n  seed: 1\n  keys:\n    a..b: {uniform: [1, 2]}\n", ":6: a..b: not a key path"},
      {"  [1, 2]\n", ":3: random: expected a mapping {count, seed, keys_from, keys}"},
  };
  for (const auto& [random, expect] : cases) {
    const std::string e = error(random);
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
    EXPECT_NE(e.find(expect), std::string::npos) << "expected '" << expect << "' in: " << e;
  }
  // The scenario's reasons come through: the value kind and the range.
  const std::string negative = "  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [-10, -5]}\n";
  const std::string listed = "  count: 2\n  seed: 1\n  keys:\n    controller.kp: {uniform: [1, 2]}\n";
  EXPECT_NE(error(negative).find("is outside [0, 5000] kg"), std::string::npos) << error(negative);
  EXPECT_NE(error(listed).find("expected a list of 3 numbers"), std::string::npos) << error(listed);
  // Varied twice, and more cases than the limit counting the draws.
  EXPECT_NE(error("  count: 2\n  seed: 1\n" + keys).find("no error"), std::string::npos);
  try {
    LoadSweep(Write(d, "s.yaml", "base: base.yaml\nproduct:\n  payload: [1, 2]\nrandom:\n  count: 2\n  seed: 1\n" + keys));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":8: payload: varied twice"), std::string::npos) << e.what();
  }
  try {
    LoadSweep(Write(d, "s.yaml", "base: base.yaml\nproduct:\n  duration: {from: 1, to: 1000, step: 1}\nrandom:\n  count: 101\n"
                                 "  seed: 1\n" + keys));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: (top level): 101000 cases, more than 100000"), std::string::npos) << e.what();
  }
}

// keys_from: a set of random keys in a file of its own, shared by sweeps; keys adds to it. --only
// draws one key alone (the others at the base's values) with the same draws as the whole sweep's,
// --count the first N draws.
TEST(Sweep, RandomKeySetsAndOneKeyAtATime) {
  const std::string d = Dir("sweep_random_set");
  Write(d, "base.yaml", kGood);
  Write(d, "set.yaml", "model_overrides.flex_damping: {uniform: [1e4, 3e4]}\ncontroller.k_pl: {uniform: [0.01, 0.03]}\n");
  const std::string head = "base: base.yaml\nrandom:\n  count: 6\n  seed: 7\n  keys_from: set.yaml\n";
  const std::string sweep = Write(d, "s.yaml", head + "  keys:\n    payload: {uniform: [300, 581]}\n");
  const Sweep all = LoadSweep(sweep);
  ASSERT_EQ(all.cases.size(), 6u);
  EXPECT_EQ(all.varied_keys, (std::vector<std::string>{"model_overrides.flex_damping", "controller.k_pl", "payload"}));
  ASSERT_EQ(all.random_keys.size(), 3u);
  EXPECT_EQ(all.random_keys[0].second, "uniform [10000, 30000]");
  const Sweep only = LoadSweep(sweep, {"controller.k_pl", 0});
  const Sweep first = LoadSweep(sweep, {"", 2});
  ASSERT_EQ(only.cases.size(), 6u);
  ASSERT_EQ(first.cases.size(), 2u);
  for (size_t c = 0; c < 6; ++c) {
    ASSERT_EQ(only.cases[c].varied.size(), 1u);
    EXPECT_EQ(only.cases[c].varied[0], all.cases[c].varied[1]) << "the same draws as the whole sweep's";
    EXPECT_EQ(only.cases[c].scenario.run.controller.k_pl, all.cases[c].scenario.run.controller.k_pl);
    EXPECT_EQ(only.cases[c].scenario.run.payload_kg, 581.0) << "the base's";
    EXPECT_EQ(only.cases[c].scenario.run.overrides.flex_damping, 2.5e4) << "the base's";
    if (c < 2) {
      EXPECT_EQ(first.cases[c].varied, all.cases[c].varied);
    }
  }
  auto error = [&](const std::string& text, const studies::SweepOptions& o = {}) {
    try {
      LoadSweep(Write(d, "bad.yaml", text), o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string bad = d + "/bad.yaml";
  std::string e = error(head + "  keys:\n    controller.k_pl: {uniform: [0, 1]}\n");
  EXPECT_NE(e.find(bad + ":7: random.keys.controller.k_pl: drawn twice (also " + d + "/set.yaml:2)"), std::string::npos) << e;
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: none.yaml\n");
  EXPECT_NE(e.find(bad + ":5: random.keys_from: cannot read '" + d + "/none.yaml'"), std::string::npos) << e;
  Write(d, "set2.yaml", "payload: {uniform: [300, 581]}\npayload.kg: {uniform: [1, 2]}\nsensors.seed: {beta: [1, 2]}\n");
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: set2.yaml\n");
  EXPECT_NE(e.find(d + "/set2.yaml:3: sensors.seed.beta: unknown distribution"), std::string::npos) << e;
  Write(d, "set3.yaml", "payload.kg: {uniform: [1, 2]}\n");
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: set3.yaml\n");
  EXPECT_NE(e.find(d + "/set3.yaml:1: payload.kg: a part of this key path is not a mapping"), std::string::npos) << e;
  e = error(head, {"payload", 0});
  EXPECT_NE(e.find("--only payload: not a random key of this sweep (its keys: model_overrides.flex_damping, controller.k_pl)"),
            std::string::npos) << e;
  e = error("base: base.yaml\nproduct:\n  payload: [300, 400]\n", {"", 3});
  EXPECT_NE(e.find("--only and --count need a random block"), std::string::npos) << e;
}

// Type 7 percentiles (R's default, numpy's linear), by hand: for n sorted values h = (n - 1) p,
// x[floor h] + frac(h) (x[floor h + 1] - x[floor h]).
TEST(Statistics, PercentilesAreType7AndTheSummaryIsOfKnownData) {
  const std::vector<double> ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.05), 1.45);   // h = 0.45
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.5), 5.5);     // h = 4.5
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.95), 9.55);   // h = 8.55
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.0), 1);
  EXPECT_DOUBLE_EQ(Percentile(ten, 1.0), 10);
  EXPECT_DOUBLE_EQ(Percentile({4}, 0.95), 4);
  EXPECT_THROW(Percentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Percentile(ten, 1.5), std::invalid_argument);
  // Unsorted: 3, 1, 2, 10 sorts to 1, 2, 3, 10; p5 h = 0.15: 1.15; median h = 1.5: 2.5; p95 h = 2.85: 3 + 0.85 * 7.
  const Distribution d = Describe({3, 1, 2, 10});
  EXPECT_EQ(d.count, 4u);
  EXPECT_DOUBLE_EQ(d.mean, 4);
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.p5, 1.15);
  EXPECT_DOUBLE_EQ(d.median, 2.5);
  EXPECT_DOUBLE_EQ(d.p95, 8.95);
  EXPECT_DOUBLE_EQ(d.max, 10);
  // Rows: numbers are metrics, nulls skipped and counted out; bools, strings, the case and its varied values are not.
  const auto rows = nlohmann::ordered_json::parse(R"([
    {"case": "case-0000", "varied": {"payload": "300"}, "ok": true, "failure": null, "x": 3, "y": null, "z": -1.5},
    {"case": "case-0001", "varied": {"payload": "400"}, "ok": false, "failure": "diverged", "x": 1, "y": null, "z": null},
    {"case": "case-0002", "varied": {"payload": "500"}, "ok": true, "failure": null, "x": 2, "y": null, "z": 0.5}])");
  const auto st = Statistics(rows);
  ASSERT_EQ(st.size(), 2u) << st.dump();
  EXPECT_EQ(st.begin().key(), "x");  // in the rows' order
  EXPECT_EQ(st["x"]["count"], 3);
  EXPECT_DOUBLE_EQ(st["x"]["mean"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(st["x"]["p5"].get<double>(), 1.1);    // 1, 2, 3: h = 0.1
  EXPECT_DOUBLE_EQ(st["x"]["p95"].get<double>(), 2.9);   // h = 1.9
  EXPECT_DOUBLE_EQ(st["x"]["median"].get<double>(), 2);
  EXPECT_EQ(st["z"]["count"], 2);
  EXPECT_DOUBLE_EQ(st["z"]["mean"].get<double>(), -0.5);
  EXPECT_DOUBLE_EQ(st["z"]["p95"].get<double>(), 0.4);   // -1.5, 0.5: h = 0.95
  EXPECT_DOUBLE_EQ(st["z"]["min"].get<double>(), -1.5);
  EXPECT_DOUBLE_EQ(st["z"]["max"].get<double>(), 0.5);
  EXPECT_EQ(std::vector<std::string>({"mean", "min", "p5", "median", "p95", "max", "count"}),
            [&] { std::vector<std::string> k; for (const auto& [key, v] : st["x"].items()) k.push_back(key); return k; }());
  EXPECT_TRUE(Statistics(nlohmann::ordered_json::array()).empty());
}

TEST(Sweep, ShardsCoverEveryCaseExactlyOnce) {
  for (int n = 1; n <= 7; ++n) {
    std::vector<int> owners(50, 0);
    for (int i = 1; i <= n; ++i)
      for (int c = 0; c < 50; ++c) owners[c] += Shard{i, n}.Owns(c);
    for (int c = 0; c < 50; ++c) EXPECT_EQ(owners[c], 1) << "case " << c << " of " << n << " shards";
  }
  EXPECT_EQ(ParseShard("2/5").index, 2);
  EXPECT_THROW(ParseShard("6/5"), InputError);
  EXPECT_THROW(ParseShard("x"), InputError);
  EXPECT_THROW(ParseShard("2/5x"), InputError) << "all of it a number";
  EXPECT_THROW(ParseShard("1.5/5"), InputError);
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "0", 1);
  const Shard s = ParseShard("");
  EXPECT_EQ(s.index, 4);
  EXPECT_EQ(s.count, 4);
  // A garbled variable is an error naming it and its value, not shard 1 of 1 (atoi's 0).
  auto error = [] {
    try {
      ParseShard("");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  setenv("SLURM_ARRAY_TASK_ID", "3abc", 1);
  EXPECT_EQ(error(), "SLURM_ARRAY_TASK_ID='3abc': expected a whole number in [0, 1000000]");
  setenv("SLURM_ARRAY_TASK_ID", "3", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "four", 1);
  EXPECT_EQ(error(), "SLURM_ARRAY_TASK_COUNT='four': expected a whole number in [0, 1000000]");
  setenv("SLURM_ARRAY_TASK_COUNT", "4", 1);
  setenv("SLURM_ARRAY_TASK_MIN", "-1", 1);
  EXPECT_EQ(error(), "SLURM_ARRAY_TASK_MIN='-1': expected a whole number in [0, 1000000]");
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  unsetenv("SLURM_ARRAY_TASK_MIN");
}

std::string SmallSweep(const std::string& d, int cases) {
  Write(d, "base.yaml", kGood);
  std::string payloads;
  for (int i = 0; i < cases; ++i) payloads += (i ? ", " : "") + std::to_string(300 + 25 * i);
  return Write(d, "s.yaml", "base: base.yaml\nproduct:\n  payload: [" + payloads + "]\n");
}

TEST(Batch, SameOutputsForOneAndTwoJobs) {
  const std::string d = Dir("batch_jobs");
  const auto sweep = LoadSweep(SmallSweep(d, 4));
  BatchOptions a{d + "/one", 1, {}, {}}, b{d + "/two", 2, {}, {}};
  const auto ra = RunBatch(sweep, a), rb = RunBatch(sweep, b);
  EXPECT_EQ(ra.failed, 0);
  EXPECT_EQ(ra.models_compiled, 1) << "four payloads, one plant";
  EXPECT_EQ(rb.models_compiled, 1);
  for (const auto& c : sweep.cases) {
    const std::string x = ReadAll(a.out_dir + "/" + c.id + "/run.csv"), y = ReadAll(b.out_dir + "/" + c.id + "/run.csv");
    EXPECT_GT(x.size(), 10000u);
    EXPECT_TRUE(x == y) << c.id;
  }
  EXPECT_EQ(ReadAll(a.out_dir + "/summary.csv"), ReadAll(b.out_dir + "/summary.csv"));
}

// One set of metrics: a batch case's static deflection and reduction are the
// paper's (against the same plant and path unloaded, and uncompensated), as
// the experiment reports them.
TEST(Batch, MetricsAreTheExperimentsForTheStockCompensatedLabPath) {
  const std::string d = Dir("batch_metrics");
  const auto sweep = LoadSweep(Write(d, "s.yaml", "base: " + ScenarioDir() + "/lab-path/compensated.yaml\n"));
  const auto r = RunBatch(sweep, BatchOptions{d + "/out", 2, {}, {}});
  ASSERT_EQ(r.failed, 0);
  const auto row = nlohmann::json::parse(ReadAll(d + "/out/case-0000/summary.json"));
  ExperimentOptions o;
  o.name = "lab-path";
  const auto e = RunExperiment(o).summary;
  const double batch_mm = row["static_deflection_mm"], exp_mm = e["static_deflection_mm"]["compensated"];
  EXPECT_NEAR(batch_mm, exp_mm, 0.05);
  EXPECT_NEAR(row["reduction_pct"].get<double>(), e["reduction_pct"].get<double>(), 0.1);
  std::printf("[ figures  ] batch %.4f mm, %.3f%%; experiment %.4f mm, %.3f%%\n", batch_mm,
              row["reduction_pct"].get<double>(), exp_mm, e["reduction_pct"].get<double>());
}

TEST(Batch, KilledBatchResumesAndLosesNothing) {
  const std::string d = Dir("batch_kill");
  const std::string sweep = SmallSweep(d, 10);
  // The uninterrupted reference.
  BatchOptions ref{d + "/ref", 2, {}, {}};
  RunBatch(LoadSweep(sweep), ref);
  // A real batch process, SIGKILLed once a few cases are complete.
  const std::string out = d + "/killed";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(CRANE_BIN, CRANE_BIN, "batch", sweep.c_str(), "--out", out.c_str(), "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(pid, 0);
  auto complete = [&] {
    int n = 0;
    for (int i = 0; i < 10; ++i) n += fs::exists(fmt::format("{}/case-{:04d}/summary.json", out, i));
    return n;
  };
  const auto start = std::chrono::steady_clock::now();
  while (complete() < 3 && std::chrono::steady_clock::now() - start < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const int before = complete();
  ASSERT_GE(before, 3);
  ASSERT_LT(before, 10) << "the batch finished before it could be killed";
  // Started again with the same command: what was complete is skipped.
  const std::string cmd = std::string(CRANE_BIN) + " batch " + sweep + " --out " + out + " --jobs 1 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find(fmt::format("{} already complete", before)), std::string::npos) << text;
  EXPECT_NE(text.find("statistics (10 rows"), std::string::npos) << text;  // crane batch prints the table
  size_t name_width = 6;  // the metric column: as wide as the longest name
  const auto resumed = nlohmann::json::parse(ReadAll(out + "/summary.json"));
  for (const auto& [metric, v] : resumed["statistics"].items()) name_width = std::max(name_width, metric.size());
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "final_tip_z_m", name_width, 10)), std::string::npos) << text;
  std::printf("[ figures  ] killed after %d of 10 cases; resumed: %s", before, text.substr(0, text.find('\n') + 1).c_str());
  for (int i = 0; i < 10; ++i) {
    const std::string c = fmt::format("/case-{:04d}/run.csv", i);
    EXPECT_TRUE(ReadAll(ref.out_dir + c) == ReadAll(out + c)) << c;
  }
  EXPECT_EQ(ReadAll(ref.out_dir + "/summary.csv"), ReadAll(out + "/summary.csv"));
}

TEST(Batch, ShardsMergeToTheLocalTable) {
  const std::string d = Dir("batch_merge");
  const auto sweep = LoadSweep(SmallSweep(d, 5));
  RunBatch(sweep, BatchOptions{d + "/all", 2, {}, {}});
  RunBatch(sweep, BatchOptions{d + "/s1", 1, {1, 2}, {}});
  const auto m0 = MergeBatches({d + "/s1"}, d + "/partial");
  EXPECT_EQ(m0.missing.size(), 2u);  // shard 2 of 2 holds cases 1 and 3
  RunBatch(sweep, BatchOptions{d + "/s2", 1, {2, 2}, {}});
  const auto m = MergeBatches({d + "/s1", d + "/s2"}, d + "/merged");
  EXPECT_TRUE(m.missing.empty());
  EXPECT_TRUE(m.duplicates.empty());
  EXPECT_EQ(ReadAll(d + "/merged/summary.csv"), ReadAll(d + "/all/summary.csv"));
  EXPECT_EQ(ReadAll(d + "/merged/summary.json"), ReadAll(d + "/all/summary.json"));  // the statistics too
  const auto dup = MergeBatches({d + "/s1", d + "/all"}, d + "/dup");
  EXPECT_EQ(dup.duplicates.size(), 3u);
}

// A sweep with random draws: the same cases, rows and statistics unsharded on two workers as in
// two shards of one worker each, merged; the statistics are those of the rows.
// `crane batch` draws a product sweep's metrics over its keys: a line for one key, a heatmap for a
// grid of two (docs/scenario.md); a zip of two keys is not a grid and gets none.
TEST(Batch, ProductSweepsDrawTheirMetricsOverTheKeys) {
  // gnuplot is a tool the suite needs (scripts/setup.sh installs it): without it this fails, never skips.
  ASSERT_EQ(std::system("command -v gnuplot > /dev/null 2>&1"), 0) << "gnuplot is not on the PATH (package gnuplot-nox)";
  const std::string d = Dir("batch_sweep_plots");
  std::string base = kGood;
  base.replace(base.find("duration: 12"), 12, "duration: 9");  // settled: 5 s judged after the ringing
  Write(d, "base.yaml", base);
  auto run = [&](const std::string& name, const std::string& sweep) {
    const std::string file = Write(d, name + ".yaml", "base: base.yaml\n" + sweep);
    FILE* p = popen((std::string(CRANE_BIN) + " batch " + file + " --jobs 2 --out " + d + "/" + name + " 2>&1").c_str(), "r");
    std::string text;
    char buf[512];
    while (p && std::fgets(buf, sizeof buf, p)) text += buf;
    EXPECT_EQ(p ? pclose(p) : -1, 0) << text;
    return text;
  };
  auto pngs = [&](const std::string& name) {
    int n = 0;
    for (const auto& f : fs::directory_iterator(d + "/" + name))
      n += f.path().filename().string().rfind("sweep_", 0) == 0 && f.path().extension() == ".png";
    return n;
  };
  const std::string one = run("one", "product:\n  payload: [400, 581, 700]\n");
  EXPECT_NE(one.find("/one/sweep_damping_ratio.png"), std::string::npos) << one;
  EXPECT_EQ(ReadAll(d + "/one/sweep_static_deflection_mm.png").substr(0, 4), "\x89PNG");
  const std::string two = run("two", "product:\n  payload: [400, 700]\n  controller.k_pl: [0.01, 0.02]\n");
  EXPECT_EQ(ReadAll(d + "/two/sweep_damping_ratio.png").substr(0, 4), "\x89PNG") << two;
  EXPECT_EQ(pngs("two"), pngs("one")) << "one figure per metric either way";
  EXPECT_GE(pngs("two"), 5);
  const std::string zip = run("zip", "zip:\n  payload: [400, 700]\n  controller.k_pl: [0.01, 0.02]\n");
  EXPECT_EQ(pngs("zip"), 0) << zip;
}

TEST(Batch, RandomSweepIsTheSameForJobsAndShards) {
  const std::string d = Dir("batch_random");
  std::string base = kGood;
  base.replace(base.find("duration: 12"), 12, "duration: 9");  // settled: 5 s judged after the ringing
  Write(d, "base.yaml", base);
  const std::string file = Write(d, "s.yaml",
                                 "base: base.yaml\nrandom:\n  count: 4\n  seed: 2026\n  keys:\n"
                                 "    payload: {uniform: [300, 700]}\n"
                                 "    model_overrides.flex_damping: {normal: [2.5e4, 2e3]}\n");
  const auto sweep = LoadSweep(file);
  const auto all = RunBatch(sweep, BatchOptions{d + "/all", 2, {}, {}});
  ASSERT_EQ(all.failed, 0);
  RunBatch(LoadSweep(file), BatchOptions{d + "/s1", 1, {1, 2}, {}});
  RunBatch(LoadSweep(file), BatchOptions{d + "/s2", 1, {2, 2}, {}});
  const auto m = MergeBatches({d + "/s2", d + "/s1"}, d + "/merged");
  EXPECT_TRUE(m.missing.empty());
  EXPECT_EQ(ReadAll(d + "/merged/summary.csv"), ReadAll(d + "/all/summary.csv"));
  EXPECT_EQ(ReadAll(d + "/merged/summary.json"), ReadAll(d + "/all/summary.json"));
  EXPECT_EQ(m.statistics, all.statistics);
  for (int i = 0; i < 4; ++i) {
    const std::string c = fmt::format("/case-{:04d}/run.csv", i);
    EXPECT_TRUE(ReadAll(d + "/all" + c) == ReadAll(d + (i % 2 ? "/s2" : "/s1") + c)) << c;
  }
  // The rows record the draws; the statistics are the rows'.
  const auto summary = nlohmann::ordered_json::parse(ReadAll(d + "/all/summary.json"));
  ASSERT_EQ(summary["rows"].size(), 4u);
  std::vector<double> z;
  for (int i = 0; i < 4; ++i) {
    const auto& row = summary["rows"][i];
    EXPECT_EQ(row["varied"]["payload"], sweep.cases[i].varied[0].second);
    z.push_back(row["final_tip_z_m"].get<double>());
  }
  const auto& st = summary["statistics"];
  EXPECT_EQ(summary["sweep"], "s");
  EXPECT_EQ(st["final_tip_z_m"]["count"], 4);
  EXPECT_DOUBLE_EQ(st["final_tip_z_m"]["mean"].get<double>(), (z[0] + z[1] + z[2] + z[3]) / 4);
  EXPECT_DOUBLE_EQ(st["final_tip_z_m"]["min"].get<double>(), *std::min_element(z.begin(), z.end()));
  EXPECT_EQ(st["static_deflection_mm"]["count"], 4);
  EXPECT_EQ(st["damping_ratio"]["count"], 4);
  // kGood's dynamic compensator is on, but its uncompensated reference still rings 7 s after the
  // impulse (zeta 0.04): no reduction can be measured against it, and each row says so.
  EXPECT_FALSE(st.contains("reduction_pct")) << st.dump();
  EXPECT_EQ(st["final_tip_range_mm"]["count"], 4);
  // final_tip_z_m, its range, static_deflection_mm, damping, the uncompensated damping, the gain and
  // its lower bound, settling, the ringing's and the bandpass's frequencies, the stiffness
  // adaptation's scale (1: off), simulated_s.
  EXPECT_EQ(st.size(), 12u) << st.dump();
  EXPECT_EQ(st["stiffness_scale"]["max"], 1.0);
  // Every gain a damping gain can be: no alias's zeta of 6e-11 (AFitThatWalksOffToAnAliasIsNotAMode).
  EXPECT_LT(st["damping_gain"]["max"].get<double>(), 100.0) << st.dump();
  for (const auto& row : summary["rows"]) {
    EXPECT_EQ(row["verdict"], "settled") << row.dump();
    EXPECT_NE(row["null_reasons"]["reduction_pct"].get<std::string>().find("the uncompensated reference run is not_settled"),
              std::string::npos);
    const double zeta = row["damping_ratio"], zeta0 = row["uncompensated_damping_ratio"];
    EXPECT_GT(zeta0, 0.0);
    EXPECT_GT(zeta, zeta0) << "the dynamic compensator damps";
    EXPECT_DOUBLE_EQ(row["damping_gain"].get<double>(), zeta / zeta0);
    EXPECT_NEAR(row["bandpass_omega_rad_s"].get<double>(), 7.177, 0.01) << "eq. 54 at x_t 3.288 m";
  }
  const double lo = st["static_deflection_mm"]["min"], hi = st["static_deflection_mm"]["max"];
  std::printf("[ figures  ] 4 random cases: static deflection %.2f to %.2f mm, damping ratio median %.4f\n", lo, hi,
              st["damping_ratio"]["median"].get<double>());
  EXPECT_GT(hi, lo) << "payloads from 300 to 700 kg deflect differently";
  // Shards drawn with another seed do not merge with these.
  fs::copy(d + "/s2", d + "/other");
  std::string manifest = ReadAll(d + "/other/manifest.json");
  manifest.replace(manifest.find("\"seed\": 2026"), 12, "\"seed\": 2027");
  Write(d + "/other", "manifest.json", manifest);
  try {
    MergeBatches({d + "/s1", d + "/other"}, d + "/mixed");
    ADD_FAILURE() << "merged shards of two seeds";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("drawn with seed 2027, not 2026"), std::string::npos) << e.what();
  }
  // `crane batch-merge` prints the table and draws one histogram per metric (gnuplot is required here;
  // its absence is checked below with a PATH that has none).
  FILE* p = popen((std::string(CRANE_BIN) + " batch-merge " + d + "/s1 " + d + "/s2 --out " + d + "/cli 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string text;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find("statistics (4 rows"), std::string::npos) << text;
  // The metric column as wide as the longest name: each row's count under "count".
  size_t name_width = 6;
  for (const auto& [metric, v] : st.items()) name_width = std::max(name_width, metric.size());
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "metric", name_width, "count")), std::string::npos) << text;
  EXPECT_NE(text.find(fmt::format("\n{:<{}} {:>6} ", "static_deflection_mm", name_width, 4)), std::string::npos)
      << text;
  EXPECT_EQ(ReadAll(d + "/cli/summary.json"), ReadAll(d + "/all/summary.json"));
  std::printf("[ figures  ] crane batch-merge:\n%s", text.c_str());
  EXPECT_EQ(std::system("command -v gnuplot > /dev/null 2>&1"), 0) << "gnuplot is not on the PATH (package gnuplot-nox)";
  // A histogram per metric that varies; a constant one is said instead (and gnuplot says nothing).
  int varying = 0;
  for (const auto& [metric, v] : st.items()) {
    const std::string png = ReadAll(d + "/cli/distribution_" + metric + ".png");
    if (v["min"] == v["max"]) {
      EXPECT_TRUE(png.empty()) << metric;
      EXPECT_NE(text.find(metric + " is "), std::string::npos) << text;
      EXPECT_NE(text.find("in all 4 cases: no " + d + "/cli/distribution_" + metric + ".png"), std::string::npos)
          << text;
      continue;
    }
    ++varying;
    EXPECT_EQ(png.substr(0, 4), "\x89PNG") << metric;
    EXPECT_NE(text.find("wrote " + d + "/cli/distribution_" + metric + ".png"), std::string::npos) << text;
  }
  EXPECT_EQ(text.find("arning"), std::string::npos) << text;
  int pngs = 0;
  for (const auto& f : fs::directory_iterator(d + "/cli")) pngs += f.path().extension() == ".png";
  EXPECT_EQ(pngs, varying);
  // Without gnuplot on the PATH: said, no plots, the tables written and exit code 0.
  p = popen(("env PATH=/nonexistent " + std::string(CRANE_BIN) + " batch-merge " + d + "/s1 " + d + "/s2 --out " + d +
             "/noplot 2>&1").c_str(), "r");
  ASSERT_NE(p, nullptr);
  text.clear();
  while (std::fgets(buf, sizeof buf, p)) text += buf;
  EXPECT_EQ(pclose(p), 0) << text;
  EXPECT_NE(text.find("gnuplot is not installed: no distribution plots"), std::string::npos) << text;
  EXPECT_NE(text.find("statistics (4 rows"), std::string::npos) << text;
  EXPECT_EQ(ReadAll(d + "/noplot/summary.json"), ReadAll(d + "/all/summary.json"));
  for (const auto& f : fs::directory_iterator(d + "/noplot")) EXPECT_NE(f.path().extension(), ".png") << f.path();
}

TEST(Batch, DivergingRunsAreRecordedAndTheBatchGoesOn) {
  // A crane whose flexible joint pushes instead of springing back: it runs away.
  const std::string d = Dir("batch_diverge");
  const fs::path mjcf = fs::path(DefaultModelPath()).parent_path();
  fs::copy_file(mjcf / "crane.xml", fs::path(d) / "crane.xml");
  std::string structure = ReadAll((mjcf / "crane_structure.xml").string());
  const auto at = structure.find("stiffness=\"1.604e6\"");
  ASSERT_NE(at, std::string::npos);
  structure.replace(at, 19, "stiffness=\"-5e8\"");
  Write(d, "crane_structure.xml", structure);
  Write(d, "bad.yaml", std::string(kGood) + "model: crane.xml\n");
  Write(d, "good.yaml", kGood);
  const auto sweep = LoadSweep(Write(d, "s.yaml", "base: bad.yaml\nproduct:\n  payload: [300, 581]\n"));
  const auto r = RunBatch(sweep, BatchOptions{d + "/out", 2, {}, {}});
  EXPECT_EQ(r.failed, 2);
  ASSERT_EQ(r.rows.size(), 2u);
  for (const auto& row : r.rows) {
    EXPECT_FALSE(row["ok"].get<bool>());
    EXPECT_EQ(row["verdict"], "diverged") << row.dump();
    const std::string why = row["failure"].get<std::string>();
    EXPECT_TRUE(why.find("past its stop") != std::string::npos || why.find("MuJoCo warning") != std::string::npos) << why;
    EXPECT_FALSE(fs::exists(d + "/out/" + row["case"].get<std::string>() + "/run.csv")) << "no CSV of a failed run";
  }
  // The good crane in the same folder structure still runs.
  const auto ok = RunBatch(LoadSweep(Write(d, "g.yaml", "base: good.yaml\n")), BatchOptions{d + "/ok", 1, {}, {}});
  EXPECT_EQ(ok.failed, 0);
}

}  // namespace
}  // namespace crane::sim
