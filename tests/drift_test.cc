// Drift after calibration (issue 23 part 4; docs/controller.md, "Drift after calibration"): the
// shipped estimator on the simulated crane whose flexible joint is 10% softer or stiffer than the
// crane it was calibrated on, on the lab path in the recommended configuration with ideal
// transducers. The stiffness adaptation (controller/compensator/stiffness_adaptation.h) must at
// least halve the residual deflection the drift leaves, and find the compliance it was given.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <yaml-cpp/yaml.h>

#include "core/errors.h"

#include "controller/kinematics/paper_paths.h"
#include "scenario/scenario.h"
#include "sim/model.h"
#include "studies/lockstep.h"
#include "studies/run_metrics.h"

namespace crane::studies {
namespace {

RunSpec LabPath(double stiffness, bool adapt, double payload = 581.0) {
  RunSpec s;
  s.name = adapt ? "adapted" : "as-trained";
  s.payload_kg = payload;
  s.from = controller::kLabPathStart;
  s.to = controller::kLabPathEnd;
  s.path_start = 8.5;  // after the window (6 s) and the static fade-in (2 s)
  s.duration = s.path_start + scenario::PathDuration(s.from, s.to) + 20.0;
  s.overrides.flex_stiffness = stiffness;
  s.controller.static_compensation = s.controller.dynamic_compensation = true;
  s.controller.stiffness.enabled = adapt;
  return s;
}

TEST(Drift, StiffnessAdaptationHalvesTheResidualOfASofterOrStifferJoint) {
  const auto model = sim::LoadModel(sim::DefaultModelPath(), {});
  const auto estimator = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());
  // The calibrated crane's joint stiffness, as the shipped MJCF has it [N m/rad].
  const int flex = mj_name2id(model.get(), mjOBJ_JOINT, "flex");
  ASSERT_GE(flex, 0) << "no joint 'flex' in the shipped MJCF";
  const double mjcf_stiffness = model->jnt_stiffness[flex];
  // The plant's own deflection by the payload, uncompensated [m]: what the compliance is.
  auto deflection = [&](const RunSpec& s) {
    const auto unloaded = RunLockstep(model.get(), UnloadedReference(s), nullptr, "");
    const auto loaded = RunLockstep(model.get(), UncompensatedReference(s), nullptr, "");
    EXPECT_TRUE(unloaded.verdict.ok() && loaded.verdict.ok());
    return FinalTipZ(unloaded) - FinalTipZ(loaded);
  };
  const double nominal = deflection(LabPath(mjcf_stiffness, false));
  for (double k : {0.9, 1.1}) {
    const RunSpec off = LabPath(k * mjcf_stiffness, false), on = LabPath(k * mjcf_stiffness, true);
    const double compliance = deflection(off) / nominal;  // C / C0 of the drifted crane
    const auto unloaded = RunLockstep(model.get(), UnloadedReference(off), nullptr, "");
    const auto a = RunLockstep(model.get(), off, &estimator, "");
    const auto b = RunLockstep(model.get(), on, &estimator, "");
    ASSERT_TRUE(unloaded.verdict.ok() && a.verdict.ok() && b.verdict.ok()) << k;
    // The residual deflection [mm], positive below the unloaded run (the paper's metric).
    const double before = (FinalTipZ(unloaded) - FinalTipZ(a)) * 1e3,
                 after = (FinalTipZ(unloaded) - FinalTipZ(b)) * 1e3;
    std::printf("[ figures  ] stiffness x%.1f: residual %+.2f mm as trained, %+.2f mm adapted (scale %.4f, plant's "
                "C / C0 %.4f, mode over eq. 54 %.4f)\n", k, before, after, b.stiffness_scale, compliance,
                b.stiffness_ratio);
    EXPECT_GT(std::abs(before), 2.0) << "the drift must cost something for the test to mean anything";
    EXPECT_LE(std::abs(after), 0.5 * std::abs(before)) << k;
    // The scale is the plant's compliance ratio (the joint's 1/k diluted by the oil columns'), within 2%.
    EXPECT_NEAR(b.stiffness_scale, compliance, 0.02 * compliance) << k;
    EXPECT_GT(std::abs(compliance - 1.0), 0.05) << "a 10% joint is more than 5% of the compliance";
    EXPECT_EQ(a.stiffness_scale, 1.0);
  }
}

// A path that starts inside the adaptation's window and fade-in is refused, naming the line: run,
// it "settles" with a wrong scale (1.11 on the calibrated crane, 88.7% where 99.2% without it).
TEST(Drift, APathInsideTheAdaptationsWindowIsRefused) {
  const std::string text =
      "name: x\npath:\n  from: [0.395, 0.6151, 4.168]\n  to: [0.4869, 0.6161, 2.015]\n  start: 0.5\n"
      "controller:\n  static_compensation: true\n  stiffness_adaptation: true\n";
  try {
    scenario::ParseScenario(YAML::Load(text), "a.yaml", "/");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.yaml:5: path.start: path.start 0.5 s is inside the stiffness adaptation's "
                                         "window and fade-in (6 + 2 s): start the path at 8 s or later"),
              std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(scenario::ParseScenario(YAML::Load(text.substr(0, text.find("  start: 0.5")) + "  start: 8\n" +
                                                     text.substr(text.find("controller:"))),
                                          "b.yaml", "/"));
}

}  // namespace
}  // namespace crane::studies
