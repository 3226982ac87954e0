// The plant's transducers (sim/sensors.h) and what they do in a run: the
// controller sees biased, noisy, quantized, delayed readings; the plant and
// its tracker are untouched; the same seed gives the same run.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "controller/path/deadband.h"
#include "plugins/hydraulic_plugins.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "sim/sensors.h"
#include "studies/lockstep.h"

namespace crane::sim {
namespace {

controller::CraneState Reading(double x) {
  controller::CraneState s;
  s.position = {x, 2 * x, 3 * x};
  s.p_a = {1e5 * x, 2e5 * x, 3e5 * x};
  s.p_b = {4e5 * x, 5e5 * x, 6e5 * x};
  return s;
}

TEST(Sensors, IdealReportsTheExactState) {
  scenario::SensorSpec spec;
  EXPECT_TRUE(spec.Ideal());
  Sensors s(spec, 0.001);
  s.Record(Reading(0.3));
  controller::CraneState out;
  out.time = 1.25;
  s.Measure(out);
  EXPECT_EQ(out.position, Reading(0.3).position);
  EXPECT_EQ(out.p_b, Reading(0.3).p_b);
  EXPECT_EQ(out.time, 1.25);
}

TEST(Sensors, BiasThenQuantization) {
  scenario::SensorSpec spec;
  spec.position_bias = {1e-3, -2e-3, 0.0};
  spec.position_resolution = 1e-4;
  spec.pressure_bias.SetAll(2e5);
  spec.pressure_resolution = 1e4;
  EXPECT_FALSE(spec.Ideal());
  Sensors s(spec, 0.001);
  s.Record(Reading(0.123456));
  controller::CraneState out;
  s.Measure(out);
  EXPECT_NEAR(out.position[0], 0.1245, 1e-12);  // 0.123456 + 0.001 to the nearest 0.1 mm
  EXPECT_NEAR(out.position[1], 0.2449, 1e-12);  // 0.246912 - 0.002
  EXPECT_NEAR(out.position[2], 0.3704, 1e-12);  // 0.370368
  EXPECT_NEAR(out.p_a[0], 210000.0, 1e-6);      // 12345.6 + 2e5 to the nearest 0.1 bar
  EXPECT_NEAR(out.p_b[2], 270000.0, 1e-6);      // 74073.6 + 2e5
}

// Independent transducers: each channel its own offset, none leaking into another.
TEST(Sensors, EachPressureChannelHasItsOwnOffset) {
  scenario::SensorSpec spec;
  spec.pressure_bias.a = {1e5, 2e5, 3e5};
  spec.pressure_bias.b = {-1e5, -2e5, -3e5};
  EXPECT_FALSE(spec.Ideal());
  Sensors s(spec, 0.001);
  const controller::CraneState exact = Reading(0.1);
  s.Record(exact);
  controller::CraneState out;
  s.Measure(out);
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(out.p_a[i] - exact.p_a[i], 1e5 * (i + 1)) << i;
    EXPECT_DOUBLE_EQ(out.p_b[i] - exact.p_b[i], -1e5 * (i + 1)) << i;
  }
}

TEST(Sensors, NoiseHasTheAskedSpreadAndTheSeedFixesIt) {
  scenario::SensorSpec spec;
  spec.position_noise = 1e-4;
  spec.pressure_noise = 3e4;
  spec.seed = 42;
  auto draw = [&](std::uint64_t seed, int n) {
    auto sp = spec;
    sp.seed = seed;
    Sensors s(sp, 0.001);
    std::vector<double> e;
    for (int k = 0; k < n; ++k) {
      s.Record(Reading(0.5));
      controller::CraneState out;
      s.Measure(out);
      e.push_back(out.position[0] - 0.5);
      e.push_back((out.p_a[1] - 1e5) / 3e4 * 1e-4);  // scaled to the position's spread
    }
    return e;
  };
  const auto a = draw(42, 5000), b = draw(42, 5000), c = draw(7, 5000);
  EXPECT_EQ(a, b) << "the same seed, the same readings";
  EXPECT_NE(a, c);
  double mean = 0, var = 0;
  for (double v : a) mean += v / a.size();
  for (double v : a) var += (v - mean) * (v - mean) / (a.size() - 1);
  // 10000 draws: the mean within 4 standard errors, the spread within 3%.
  EXPECT_LT(std::abs(mean), 4 * 1e-4 / std::sqrt(10000.0));
  EXPECT_NEAR(std::sqrt(var), 1e-4, 3e-6);
}

TEST(Sensors, DelayReturnsTheReadingThatManyStepsAgo) {
  scenario::SensorSpec spec;
  spec.delay = 0.005;  // 5 steps of 1 ms
  Sensors s(spec, 0.001);
  EXPECT_EQ(s.delay_steps(), 5);
  for (int k = 0; k <= 20; ++k) {
    s.Record(Reading(k));
    controller::CraneState out;
    s.Measure(out);
    // Before 5 steps have passed: the first reading (the crane at rest where it started).
    EXPECT_EQ(out.position[0], std::max(0, k - 5)) << "step " << k;
  }
}

// In a run: the realistic sensors change what the controller sees and so
// the result, repeatably; the plant's exact tip is still what is measured.
TEST(SensorsInARun, RealisticSensorsChangeTheResultRepeatably) {
  auto sc = scenario::LoadScenario(scenario::ScenarioDir() + "/lab-path/compensated.yaml");
  sc.run.duration = 8.0;  // enough to move: the path starts at 0.5 s
  const auto est = scenario::EstimatorFor(sc);
  auto model = LoadModel(DefaultModelPath());
  const auto ideal = studies::RunLockstep(model.get(), sc.run, est ? &*est : nullptr, "");
  sc.run.sensors.position_noise = 2.5e-6;
  sc.run.sensors.position_bias = {4e-5, -4e-5, 4e-5};
  sc.run.sensors.pressure_noise = 4e4;
  sc.run.sensors.pressure_bias.SetAll(2e5);
  sc.run.sensors.pressure_resolution = 1e4;
  sc.run.sensors.delay = 0.002;
  const auto real1 = studies::RunLockstep(model.get(), sc.run, est ? &*est : nullptr, "");
  const auto real2 = studies::RunLockstep(model.get(), sc.run, est ? &*est : nullptr, "");
  ASSERT_TRUE(ideal.completed && real1.completed) << real1.failure;
  EXPECT_EQ(real1.tip_z, real2.tip_z) << "the same seed, the same run";
  double worst = 0;
  for (size_t i = 0; i < ideal.tip_z.size(); ++i) worst = std::max(worst, std::abs(real1.tip_z[i] - ideal.tip_z[i]));
  EXPECT_GT(worst, 1e-5) << "the sensors reach the controller";
  EXPECT_LT(worst, 5e-3) << "and do not wreck a short run";
}

// `model_overrides.deadband_scale` in a scenario's text, through the parser to the compiled
// plant: every valve's deadband scaled, the controller's eq. 66 still inverting Table 6's. The
// same file without the key is the baseline, so a parser that dropped the key (or sent it to the
// controller's `deadband_scale`) fails here.
TEST(SensorsInARun, DeadbandScaleIsThePlantsNotTheControllers) {
  const std::string dir = scenario::ScenarioDir() + "/lab-path";
  const std::string base = "name: deadband\npayload: 581\npath:\n  from: [0.395, 0.6151, 4.168]\n"
                           "  to: [0.4869, 0.6161, 2.015]\n";
  const auto plain = scenario::ParseScenario(YAML::Load(base), "deadband.yaml", dir);
  const auto wide =
      scenario::ParseScenario(YAML::Load(base + "model_overrides:\n  deadband_scale: 1.5\n"), "deadband.yaml", dir);
  struct Deadbands {
    double out[3], in[3];
  };
  auto plant = [](const scenario::Scenario& sc) {
    auto model = LoadModel(DefaultModelPath(), sc.run.plugin_overrides);
    auto data = MakeData(model.get());
    const CraneModel crane(model.get());
    Deadbands b;
    for (int i = 0; i < 2; ++i) {
      const auto* c = plugins::CylinderCircuitOf(model.get(), data.get(), crane.actuators()[i]);
      EXPECT_NE(c, nullptr);
      b.out[i] = c ? c->valve.deadband_out : 0.0;
      b.in[i] = c ? c->valve.deadband_in : 0.0;
    }
    const auto* t = plugins::TelescopeCircuitOf(model.get(), data.get(), crane.actuators()[2]);
    EXPECT_NE(t, nullptr);
    b.out[2] = t ? t->valve.deadband_out : 0.0;
    b.in[2] = t ? t->valve.deadband_in : 0.0;
    return b;
  };
  const Deadbands table6 = plant(plain), scaled = plant(wide);
  const controller::Deadband nominal[3] = {controller::kMainDeadband, controller::kKnuckleDeadband,
                                           controller::kTelescopeDeadband};
  for (int i = 0; i < 3; ++i) {
    // Without the key the MJCF's deadbands are Table 6's; with it each is 1.5 times that.
    EXPECT_NEAR(table6.out[i], nominal[i].out, 1e-12) << "valve " << i;
    EXPECT_NEAR(table6.in[i], nominal[i].in, 1e-12) << "valve " << i;
    EXPECT_NEAR(scaled.out[i], 1.5 * nominal[i].out, 1e-12) << "valve " << i << ": the plant's deadband is not scaled";
    EXPECT_NEAR(scaled.in[i], 1.5 * nominal[i].in, 1e-12) << "valve " << i << ": the plant's deadband is not scaled";
    // The controller's belief stays Table 6's, and unscaled.
    EXPECT_EQ(wide.run.controller.deadband[i].out, plain.run.controller.deadband[i].out) << "valve " << i;
    EXPECT_EQ(wide.run.controller.deadband[i].in, plain.run.controller.deadband[i].in) << "valve " << i;
    EXPECT_NEAR(wide.run.controller.deadband[i].out, nominal[i].out, 1e-12) << "valve " << i;
  }
  EXPECT_EQ(wide.run.controller.deadband_scale, 1.0) << "the plant's key must not reach the controller's";
  // The resolved scenario says it too, and reads back to the same plant.
  const auto again = scenario::ParseScenario(YAML::Load(scenario::ScenarioYaml(wide)), "resolved.yaml", dir);
  EXPECT_EQ(again.run.plugin_overrides, wide.run.plugin_overrides);
}

}  // namespace
}  // namespace crane::sim
