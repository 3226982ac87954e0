// Sweep files: products, zips and ranges, `set:`, errors naming their key, the
// shipped sweeps, and the shards a Slurm array cuts a sweep into.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "scenario/scenario.h"
#include "studies/batch.h"
#include "tests/scenario_test_data.h"
#include "tests/test_files.h"

namespace crane::studies {
namespace fs = std::filesystem;
using test::Dir;
using test::kGood;
using test::Write;
namespace {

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
  const auto x = LoadSweep(
      Write(d, "x.yaml",
            "base: base.yaml\nproduct:\n  controller.k_pl: {from: 0.0, to: 0.03, step: 0.01, end: exclusive}\n"));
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
  EXPECT_NE(error("base: base.yaml\nzip:\n  payload: [1, 2]\n  duration: [10]\n").find("zip.duration: has 1 values"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  controller.kpp: [1]\n").find(":3: controller.kpp: case-0000"),
            std::string::npos)
      << error("base: base.yaml\nproduct:\n  controller.kpp: [1]\n");
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: {from: 0, to: 1, step: 0}\n").find("step > 0"),
            std::string::npos);
  EXPECT_NE(error("base: none.yaml\n").find("cannot read the scenario"), std::string::npos);
  // A bad value is blamed on the sweep's line alone, not on the base file's (issue 22 part 5).
  const std::string negative = error("base: base.yaml\nproduct:\n  payload: [300, -1]\n");
  EXPECT_EQ(negative, d + "/s.yaml:3: payload: case-0001: -1 is outside [0, 5000] kg");
  EXPECT_EQ(negative.find("base.yaml"), std::string::npos) << negative;
  // Found in review: each was a crash, a wrong line or a silent acceptance.
  EXPECT_NE(error("base: base.yaml\nproduct:\n  \"\": [1, 2]\n").find(":3: : not a key path"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct: {}\n").find(":2: product: is empty"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nname: ../x\n").find(":2: name: '../x' must be one word"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload.x: [1]\n")
                .find(":3: payload.x: a part of this key path is not a mapping"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: [300]\n  p: [1]\n").find(":4: p: case-0000"),
            std::string::npos)
      << "the error is the unknown key's, not payload's";
  EXPECT_NE(error("base: base.yaml\nbase: base.yaml\n").find(":2: base: given twice"), std::string::npos);
  EXPECT_NE(error("").find(":1: (top level)"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: {from: 0, to: 1e300, step: 1e-300}\n")
                .find("more than 100000 values"),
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
  EXPECT_NE(error("base: base.yaml\nproduct:\n  payload: [1, 2, 3]\n  duration: " + big + "\n")
                .find(":1: (top level): 196608 cases"),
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
  EXPECT_NE(error("base: base.yaml\nset:\n  controller.kpp: 1\n").find(":3: set.controller.kpp: case-0000"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset:\n  payload: 300\nproduct:\n  payload: [1, 2]\n")
                .find(":5: payload: varied and fixed by set: (line 3)"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset: [payload]\n").find(":2: set: expected a mapping"), std::string::npos);
  EXPECT_NE(error("base: base.yaml\nset:\n  payload.x: 1\n")
                .find(":3: set.payload.x: a part of this key path is not a mapping"),
            std::string::npos);
  EXPECT_NE(error("base: base.yaml\nfix: {}\n").find("unknown key (base, name, set, product, zip, random, spec)"),
            std::string::npos);
}

// Every shipped sweep loads; the four robustness studies are 200 cranes each, the same cranes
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
             dyn = LoadSweep(dir + "robustness-dynamic.yaml"), cal = LoadSweep(dir + "robustness-calibrated.yaml");
  ASSERT_EQ(rec.cases.size(), 200u);
  ASSERT_EQ(cal.cases.size(), 200u);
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
    EXPECT_EQ(rec.cases[i].varied, cal.cases[i].varied) << i;  // each of them calibrated on itself
    EXPECT_EQ(rec.cases[i].scenario.run.plugin_overrides, paper.cases[i].scenario.run.plugin_overrides) << i;
    EXPECT_EQ(rec.cases[i].scenario.run.sensors.pressure_bias, paper.cases[i].scenario.run.sensors.pressure_bias) << i;
    EXPECT_EQ(paper.cases[i].scenario.run.payload_kg, 581.0);
    const double payload = rec.cases[i].scenario.run.payload_kg;
    EXPECT_TRUE(payload >= 290.0 && payload <= 581.0) << payload;
    // Independent transducers: main's two offsets are not one number.
    const auto& pb = rec.cases[i].scenario.run.sensors.pressure_bias;
    EXPECT_NE(pb.a[0], pb.b[0]) << i;
  }
  // Every crane its own plant (the imperfection set draws plugin attributes: bulk_modulus,
  // deadband_scale, cylinder_friction), all on one MJCF file: the 200-case study compiles 200
  // models (crane batch's models_compiled; each when its case runs, at most --jobs resident).
  std::set<scenario::PluginOverrides> plants;
  for (const auto& c : rec.cases) {
    EXPECT_EQ(c.scenario.model_path, rec.cases[0].scenario.model_path);
    plants.insert(c.scenario.run.plugin_overrides);
  }
  EXPECT_EQ(plants.size(), 200u);
  std::printf("[ figures  ] sweeps/robustness.yaml: %zu cases on %zu plants\n", rec.cases.size(), plants.size());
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

}  // namespace
}  // namespace crane::studies
