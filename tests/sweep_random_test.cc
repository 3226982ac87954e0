// A sweep's random block: draws crossed with the product and zip, each draw a
// function of (seed, key, draw), the distributions' moments and ranges, key sets,
// one key at a time, and bad blocks naming file, line and key.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "scenario/keys.h"
#include "scenario/scenario.h"
#include "studies/batch.h"
#include "studies/statistics.h"
#include "tests/scenario_test_data.h"
#include "tests/test_files.h"

namespace crane::studies {
using test::Dir;
using test::kGood;
using test::Write;
namespace {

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
  EXPECT_EQ(s.varied_keys,
            (std::vector<std::string>{"payload", "duration", "model_overrides.flex_damping", "controller.k_pl"}));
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
  EXPECT_NEAR(sd(u), usd,
              4 * usd * std::sqrt(0.2 / n));  // a uniform's sample sd has sd sqrt((mu4 - sd^4) / (4 sd^2 n))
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
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [5, 5]}\n",
       ":6: random.keys.payload.uniform: needs a < b, found [5, 5]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [7, 5]}\n",
       ":6: random.keys.payload.uniform: needs a < b"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {normal: [500, -1]}\n",
       ":6: random.keys.payload.normal: needs sd >= 0, found -1"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {integer: [1.5, 9]}\n",
       ":6: random.keys.sensors.seed.integer: needs whole numbers 0 <= a <= b <= 2^53, found [1.5, 9]"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {integer: [9, 3]}\n",
       ":6: random.keys.sensors.seed.integer: needs whole numbers"},
      {"  count: 2\n  seed: 1\n  keys:\n    sensors.seed: {uniform: [1, 9]}\n", ":6: sensors.seed: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [300]}\n",
       ":6: random.keys.payload.uniform: expected a list of 2 numbers [a, b]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {normal: 5}\n",
       ":6: random.keys.payload.normal: expected a list of 2 numbers [mean, sd]"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [x, 5]}\n",
       ":6: random.keys.payload.uniform: expected a number, found 'x'"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [.nan, 5]}\n",
       ":6: random.keys.payload.uniform: expected a number"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {beta: [1, 2]}\n",
       ":6: random.keys.payload.beta: unknown distribution (uniform, normal, integer)"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [1, 2], normal: [1, 2]}\n",
       ":6: random.keys.payload: expected {uniform: [a, b]}, {normal: [mean, sd]} or {integer: [a, b]}"},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: [1, 2]\n", ":6: random.keys.payload: expected {uniform"},
      // Keys go the way of product's and zip's: the scenario's own checks, pointed at the sweep's line.
      {"  count: 2\n  seed: 1\n  keys:\n    controller.kpp: {uniform: [1, 2]}\n", ":6: controller.kpp: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload: {uniform: [-10, -5]}\n", ":6: payload: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    controller.kp: {uniform: [1, 2]}\n", ":6: controller.kp: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    controller.position_control: {uniform: [0, 1]}\n",
       ":6: controller.position_control: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    deploy.tracking_error_cycles: {uniform: [10, 20]}\n",
       ":6: deploy.tracking_error_cycles: case-0000: "},
      {"  count: 2\n  seed: 1\n  keys:\n    payload.x: {uniform: [1, 2]}\n",
       ":6: payload.x: a part of this key path is not a mapping"},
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
    LoadSweep(
        Write(d, "s.yaml", "base: base.yaml\nproduct:\n  payload: [1, 2]\nrandom:\n  count: 2\n  seed: 1\n" + keys));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":8: payload: varied twice"), std::string::npos) << e.what();
  }
  try {
    LoadSweep(Write(d, "s.yaml",
                    "base: base.yaml\nproduct:\n  duration: {from: 1, to: 1000, step: 1}\nrandom:\n  count: 101\n"
                    "  seed: 1\n" +
                        keys));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: (top level): 101000 cases, more than 100000"), std::string::npos)
        << e.what();
  }
}

// keys_from: a set of random keys in a file of its own, shared by sweeps; keys adds to it. --only
// draws one key alone (the others at the base's values) with the same draws as the whole sweep's,
// --count the first N draws.
TEST(Sweep, RandomKeySetsAndOneKeyAtATime) {
  const std::string d = Dir("sweep_random_set");
  Write(d, "base.yaml", kGood);
  Write(d, "set.yaml",
        "model_overrides.flex_damping: {uniform: [1e4, 3e4]}\ncontroller.k_pl: {uniform: [0.01, 0.03]}\n");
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
  EXPECT_NE(e.find(bad + ":7: random.keys.controller.k_pl: drawn twice (also " + d + "/set.yaml:2)"), std::string::npos)
      << e;
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: none.yaml\n");
  EXPECT_NE(e.find(bad + ":5: random.keys_from: cannot read '" + d + "/none.yaml'"), std::string::npos) << e;
  Write(d, "set2.yaml",
        "payload: {uniform: [300, 581]}\npayload.kg: {uniform: [1, 2]}\nsensors.seed: {beta: [1, 2]}\n");
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: set2.yaml\n");
  EXPECT_NE(e.find(d + "/set2.yaml:3: sensors.seed.beta: unknown distribution"), std::string::npos) << e;
  Write(d, "set3.yaml", "payload.kg: {uniform: [1, 2]}\n");
  e = error("base: base.yaml\nrandom:\n  count: 2\n  seed: 7\n  keys_from: set3.yaml\n");
  EXPECT_NE(e.find(d + "/set3.yaml:1: payload.kg: a part of this key path is not a mapping"), std::string::npos) << e;
  e = error(head, {"payload", 0});
  EXPECT_NE(
      e.find(
          "--only payload: not a random key of this sweep (its keys: model_overrides.flex_damping, controller.k_pl)"),
      std::string::npos)
      << e;
  e = error("base: base.yaml\nproduct:\n  payload: [300, 400]\n", {"", 3});
  EXPECT_NE(e.find("--only and --count need a random block"), std::string::npos) << e;
}

}  // namespace
}  // namespace crane::studies
