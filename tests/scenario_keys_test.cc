// The key table (scenario/keys.h) serves the reader, the writer and a sweep's
// assignments for every key; values stay typed from the YAML to the run; a
// sweep's bad value is blamed on the sweep's own line. Links crane::scenario
// alone (no MuJoCo).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "core/number.h"
#include "scenario/document.h"
#include "scenario/keys.h"
#include "scenario/scenario.h"
#include "scenario/sweep.h"
#include "tests/test_files.h"

namespace crane::scenario {
namespace {

const char* kBase =
    "name: base\n"
    "payload: 581\n"
    "path:\n"
    "  from: [0.395, 0.6151, 3.288]\n";

// A value of the key's kind inside its range, unlike the default, with 17 significant digits
// where a number can have them (so that any text with fewer would change it).
Value Sample(const Key& k) {
  auto number = [&](double share) {
    if (k.kind == Kind::kWhole)
      return std::floor(k.lo + (k.hi - k.lo) * share) == k.lo ? k.lo + 1 : std::floor(k.lo + (k.hi - k.lo) * share);
    return k.lo + (k.hi - k.lo) * share;
  };
  if (k.path == "name") return std::string("sample");
  if (k.path == "model") return std::string("/elsewhere/crane.xml");
  if (k.path == "weights") return std::string("/elsewhere/weights.json");
  if (k.path == "controller.preset") return std::string("paper");
  if (k.path == "calibration.campaign") return std::string("realistic");
  if (k.path == "path.from") return Triple{0.39512345678901234, 0.6151, 3.288};
  if (k.path == "path.to") return Triple{0.41234567890123456, 0.6123456789012345, 3.1234567890123457};
  // The CAN layer's ranges: each min below its max (Resolve checks it).
  if (k.path == "deploy.position_min") return Triple{0.012345678901234567, 0.023456789012345678, 0.5};
  if (k.path == "deploy.position_max") return Triple{0.91234567890123456, 0.9345678901234567, 9.5};
  if (k.path == "impulses")
    return std::vector<Impulse>{{1.2345678901234567, 0.1, 1234.5678901234567}, {5, 0.25, -300}};
  switch (k.kind) {
    case Kind::kNumber:
    case Kind::kWhole:
      return number(0.12345678901234567);
    case Kind::kBool:
      return !std::get<bool>(*k.get(Scenario{}));
    case Kind::kTriple:
      return Triple{number(0.12345678901234567), number(0.23456789012345678), number(0.34567890123456789)};
    default:
      break;
  }
  ADD_FAILURE() << k.path << ": no sample of its kind";
  return 0.0;
}

TEST(KeyTable, EveryKeyIsReadAndWrittenBackByTheSameTable) {
  const Document base = ReadDocument(YAML::Load(kBase), "base.yaml");
  const Scenario defaults = Resolve(base, "/");
  int written = 0;
  for (const auto& k : Keys()) {
    const Value v = Sample(k);
    Document doc = base;
    // The calibration's settings are written only when a campaign is on.
    if (k.path.starts_with("calibration.") && k.path != "calibration.campaign")
      doc.Set(Assign("calibration.campaign", std::string("noise-free"), {"sweep.yaml", 6, "calibration.campaign"}));
    doc.Set(Assign(k.path, v, {"sweep.yaml", 7, k.path}));
    const Scenario a = Resolve(doc, "/");
    const std::string yaml = ScenarioYaml(a);
    EXPECT_NE(yaml, ScenarioYaml(defaults)) << k.path << ": the value changed nothing";
    const Scenario b = ParseScenario(YAML::Load(yaml), "resolved.yaml", "/");
    EXPECT_EQ(ScenarioYaml(b), yaml) << k.path;
    if (const auto got = k.get(a)) {
      EXPECT_TRUE(*got == v) << k.path << ": set " << Text(v) << ", run has " << Text(*got);
      ASSERT_TRUE(k.get(b).has_value()) << k.path << ": not written back";
      EXPECT_TRUE(*k.get(b) == v) << k.path << ": written back as " << Text(*k.get(b)) << ", not " << Text(v);
      ++written;
    }
  }
  EXPECT_GE(written, 60);
  std::printf("[ figures  ] %zu keys in the table, %d written back bit for bit\n", Keys().size(), written);
}

// Numbers are written in their shortest exact form (issue 22 part 5), and a file's value reads as
// the same double.
TEST(KeyTable, ValuesAreWrittenAsWritten) {
  const Scenario s =
      ParseScenario(YAML::Load(std::string(kBase) + "controller:\n  k_pl: 0.0123\n"
                                                    "model_overrides:\n  bulk_modulus: 1.2345678901234567e9\n"),
                    "a.yaml", "/");
  const std::string yaml = ScenarioYaml(s);
  EXPECT_NE(yaml.find("from: [0.395, 0.6151, 3.288]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("k_pl: 0.0123\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("bulk_modulus: 1234567890.1234567\n"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("0.39500000000000002"), std::string::npos) << yaml;
  EXPECT_EQ(s.run.plugin_overrides.at("knuckle").at("bulk_liquid"), 1.2345678901234567e9);
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::Dir("scenario_sweep");
    test::Write(dir_, "base.yaml", kBase);
  }
  Sweep Load(const std::string& text) { return LoadSweepCases(test::Write(dir_, "s.yaml", text)); }
  std::string Error(const std::string& text) {
    try {
      Load(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  std::string dir_;
};

// A range's and a draw's value reach the run as the double they are: through {:.12g} text each
// of these would have changed.
TEST_F(SweepTest, RangesAndDrawsReachTheRunUnrounded) {
  const auto s = Load(
      "base: base.yaml\nproduct:\n"
      "  model_overrides.bulk_modulus: {from: 1.00000000000001e9, to: 1.00000000200001e9, step: 1}\n"
      "random:\n  count: 3\n  seed: 5\n  keys:\n    model_overrides.flex_damping: {uniform: [1e4, 3e4]}\n");
  ASSERT_EQ(s.cases.size(), 3u * 3u);
  const double bulk[] = {1000000000.00001, 1000000001.00001, 1000000002.00001};
  for (size_t c = 0; c < s.cases.size(); ++c) {
    const auto& run = s.cases[c].scenario.run;
    EXPECT_EQ(run.plugin_overrides.at("main").at("bulk_liquid"), bulk[c / 3]) << c;
    EXPECT_NE(*ParseNumber(fmt::format("{:.12g}", bulk[c / 3])), bulk[c / 3]) << "12 digits would round it";
    const double drawn = *run.overrides.flex_damping;
    EXPECT_EQ(*ParseNumber(s.cases[c].varied[1].second), drawn) << "what the case shows is what it runs";
    EXPECT_NE(*ParseNumber(fmt::format("{:.12g}", drawn)), drawn) << c << ": a draw of more than 12 digits";
  }
  EXPECT_EQ(s.cases[3].varied[0].second, "1000000001.00001");
  // A decimal range is its decimals: 0.1 + 2 * 0.1 is 0.30000000000000004, the range's third value 0.3.
  const auto r = Load("base: base.yaml\nproduct:\n  controller.k_pl: {from: 0.1, to: 0.3, step: 0.1}\n");
  ASSERT_EQ(r.cases.size(), 3u);
  EXPECT_EQ(r.cases[2].scenario.run.controller.k_pl, 0.3);
  EXPECT_EQ(r.cases[2].varied[0].second, "0.3");
}

// An out-of-range value of the sweep's is blamed on the sweep's line, with the case, and on
// nothing else (issue 22 part 5); an error of the base's on the base's line.
TEST_F(SweepTest, ABadValueNamesOnlyItsOwnLine) {
  const std::string s = dir_ + "/s.yaml";
  EXPECT_EQ(Error("base: base.yaml\nproduct:\n  payload: [300, 7000]\n"),
            s + ":3: payload: case-0001: 7000 is outside [0, 5000] kg");
  EXPECT_EQ(Error("base: base.yaml\nset:\n  controller.kp: [1, 2, -3]\n"),
            s + ":3: set.controller.kp: case-0000: controller.kp[2]: -3 is outside [0, 1000] 1/m");
  const std::string drawn =
      Error("base: base.yaml\nrandom:\n  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [-10, -5]}\n");
  EXPECT_EQ(drawn.rfind(s + ":6: payload: case-0000: -", 0), 0u) << drawn;
  EXPECT_EQ(drawn.find("base.yaml"), std::string::npos) << drawn;
  // A derived value the sweep's key makes too long is blamed on that key.
  const std::string slow = Error("base: base.yaml\nset:\n  path.to: [0.45, 0.6151, 2]\n  path.speed_fraction: 1e-6\n");
  EXPECT_EQ(slow.rfind(s + ":4: set.path.speed_fraction: case-0000: 1e-06 gives a path duration of", 0), 0u) << slow;
  test::Write(dir_, "bad.yaml", std::string(kBase) + "duration: -1\n");
  const std::string base = Error("base: bad.yaml\nproduct:\n  payload: [300]\n");
  EXPECT_EQ(base, s + ": " + dir_ + "/bad.yaml:5: duration: -1 is outside (0, 36000] s");
}

// A sweep's value may be a section's mapping: the keys it names, over the base's others.
TEST_F(SweepTest, ASectionValueSetsTheKeysItNames) {
  test::Write(dir_, "base.yaml", std::string(kBase) + "controller:\n  k_pl: 0.02\n");
  const auto s = Load("base: base.yaml\nproduct:\n  controller: [{ki: [1, 2, 3]}, {preset: paper}]\n");
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].scenario.run.controller.ki, (Triple{1, 2, 3}));
  EXPECT_EQ(s.cases[0].scenario.run.controller.k_pl, 0.02) << "the base's";
  EXPECT_EQ(s.cases[1].scenario.run.controller.ki, (Triple{0, 0, 0})) << "the paper's";
  EXPECT_EQ(s.cases[1].scenario.run.controller.k_pl, 0.02) << "the base's over the preset";
}

}  // namespace
}  // namespace crane::scenario
