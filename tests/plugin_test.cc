// The hydraulic plugins in the MuJoCo crane (mjcf/crane.xml): each test
// measures the model; tolerances are stated next to the figures they bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kinematics/kinematics.h"
#include "controller/kinematics/paper_paths.h"
#include "hydraulics/circuit.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_plugins.h"
#include "sim/analysis.h"
#include "studies/hydraulic_analysis.h"
#include "sim/model.h"
#include "tests/crane_fixture.h"

namespace crane::sim {
using namespace crane::studies;  // the runs and measurements on the plant
namespace {

using kinematics::CylinderPositions;
using testing::kLabEnd;
using testing::kLabStart;

class Hydraulic : public testing::CraneFixture {
 protected:
  void SetUp() override {
    CraneFixture::SetUp();
    ASSERT_TRUE(crane_->hydraulic());
  }
  const std::array<int, 6>& acts() const { return crane_->actuators(); }
  void Rest(const CylinderPositions& x) {
    SolveStatic(m(), d(), *crane_, x);
    HoldWithActuators(m(), d(), *crane_);
    mj_forward(m(), d());
  }
  void Run(double seconds) {
    const double t0 = d()->time;
    while (d()->time - t0 < seconds - 1e-9) mj_step(m(), d());
    mj_forward(m(), d());
  }
  const hydraulics::CylinderCircuitParams& Circuit(int i) {
    const auto* p = plugins::CylinderCircuitOf(m(), d(), acts()[i]);
    EXPECT_NE(p, nullptr);
    return *p;
  }
};

// 1. Load-independent flow: 1/k_ff of Table 7 within 5% (main, knuckle) or
// 15% (telescope), and within 5% of itself with and without the payload.
TEST_F(Hydraulic, FullCommandVelocityIsTable7AndIndependentOfThePayload) {
  const auto loaded = MeasureFeedforward(m(), d(), *crane_);
  crane_->SetPayload(m(), d(), 0.0);
  const auto empty = MeasureFeedforward(m(), d(), *crane_);
  ASSERT_EQ(loaded.size(), 8u);
  for (size_t i = 0; i < loaded.size(); ++i) {
    const auto& f = loaded[i];
    const double tol = f.circuit == 2 ? 0.15 : 0.05;
    EXPECT_NEAR(f.model_m_s, f.paper_m_s, tol * f.paper_m_s) << f.name << " u " << f.command;
    EXPECT_NEAR(empty[i].model_m_s, f.model_m_s, 0.05 * f.model_m_s) << f.name << " u " << f.command;
  }
}

// 2. Deadband: commands inside Table 6's deadband move nothing; just past it they do.
TEST_F(Hydraulic, NoMotionInsideTheDeadband) {
  struct Case { int circuit; double deadband; };
  const Case cases[] = {{0, 0.24}, {0, -0.22}, {1, 0.20}, {1, -0.31}, {2, 0.33}, {2, -0.33}};
  for (const auto& k : cases) {
    const CylinderPositions x = k.circuit == 2 ? CylinderPositions{kLabStart.x_m, kLabStart.x_k, 3.0} : kLabStart;
    const double inside = std::abs(SteadyVelocity(m(), d(), *crane_, k.circuit, 0.95 * k.deadband, x, 0.5, 3.0));
    const double outside = std::abs(
        SteadyVelocity(m(), d(), *crane_, k.circuit, k.deadband + std::copysign(0.1, k.deadband), x, 0.5, 3.0));
    std::printf("[ figures  ] circuit %d, deadband %+.2f: |v| %.2e m/s at 0.95x, %.4f m/s at +0.1 past it\n", k.circuit,
                k.deadband, inside, outside);
    EXPECT_LT(inside, 2e-5) << "circuit " << k.circuit << " deadband " << k.deadband;  // < 0.05 mm in 2.5 s
    EXPECT_GT(outside, 2e-3) << "circuit " << k.circuit << " deadband " << k.deadband;
  }
}

// 3. Load holding: after a motion, valves closed, the payload hanging: drift
// below 1 mm over 60 s.
TEST_F(Hydraulic, ClosedValvesHoldThePayloadFor60s) {
  Rest(kLabEnd);
  d()->ctrl[acts()[0]] = 0.6;
  d()->ctrl[acts()[1]] = -0.6;
  Run(1.5);
  d()->ctrl[acts()[0]] = 0.0;
  d()->ctrl[acts()[1]] = 0.0;
  Run(1.0);  // spool closed, oil settled
  const auto m0 = crane_->Reading(m(), d(), 0), k0 = crane_->Reading(m(), d(), 1), t0 = crane_->Reading(m(), d(), 2);
  Run(60.0);
  std::printf("[ figures  ] drift over 60 s: main %.3e m, knuckle %.3e m, telescope %.3e m\n",
              crane_->Reading(m(), d(), 0).position - m0.position, crane_->Reading(m(), d(), 1).position - k0.position,
              crane_->Reading(m(), d(), 2).position - t0.position);
  EXPECT_LT(std::abs(crane_->Reading(m(), d(), 0).position - m0.position), 1e-3);
  EXPECT_LT(std::abs(crane_->Reading(m(), d(), 1).position - k0.position), 1e-3);
  EXPECT_LT(std::abs(crane_->Reading(m(), d(), 2).position - t0.position), 1e-3);
}

// 4. Static pressure: at rest the main cylinder's load pressure (eq. 52)
// times its piston area balances the gravity load within 2%. The load comes
// from the model's masses (subtree centre of mass about the main joint) and
// the linkage's lever arm from eq. 22-28, not from the plugin.
TEST_F(Hydraulic, MainLoadPressureBalancesGravity) {
  crane_->SetPayload(m(), d(), 0.0);
  Rest(kLabEnd);
  crane_->SetPayload(m(), d(), 581.0);  // hang the payload on the held crane
  Run(40.0);                             // let the ringing die out
  const auto r = crane_->Reading(m(), d(), 0);
  const auto& c = Circuit(0);
  const double phi = c.cylinder.AreaB() / c.cylinder.AreaA();
  const double p_load = r.p_a - phi * r.p_b;  // eq. 52
  const int joint = m()->actuator_trnid[2 * acts()[0]];
  const int body = m()->jnt_bodyid[joint];
  const double mass = m()->body_subtreemass[body];
  const double arm = d()->subtree_com[3 * body] - d()->xanchor[3 * joint];
  const double torque = mass * 9.81 * arm;  // about -y, lifting positive
  const auto& g = crane_->geometry();
  const double slope = *kinematics::JointAngleSlope(g.main.lengths, r.position + g.main_range.reference_length);
  const double force = torque * slope;  // F = tau dtheta/dL
  std::printf("[ figures  ] p_L A_a = %.1f N, gravity load %.1f N (%+.3f%%)\n", p_load * c.cylinder.AreaA(), force,
              100.0 * (p_load * c.cylinder.AreaA() - force) / force);
  EXPECT_NEAR(p_load * c.cylinder.AreaA(), force, 0.02 * force);
  EXPECT_GT(force, 1e5);  // ~ 200 kN: a real load, not a trivial zero
}

// 5. The telescope's sequence (section 5, Figure 21): out-stroke, stages 1
// and 2 (smaller b-side area) move first, the inner one leading; 3 and 4
// follow, slightly faster.
TEST_F(Hydraulic, TelescopeSequenceIsTheCircuits) {
  const auto out = MeasureTelescopeSequence(m(), d(), *crane_, 1.0);
  EXPECT_EQ(out.order[0], 1);
  EXPECT_EQ(out.order[1], 2);
  for (int s : {2, 3}) {
    EXPECT_GT(out.start_s[s], out.end_s[0]) << "stage " << s + 1 << " starts before stage 1 is out";
    EXPECT_GT(out.start_s[s], 0.9 * out.end_s[1]) << "stage " << s + 1 << " starts long before stage 2 is out";
  }
  for (int s = 0; s < 4; ++s) EXPECT_FALSE(std::isnan(out.end_s[s])) << "stage " << s + 1 << " never got out";
  const auto& g = crane_->geometry();
  const double stages12 = g.telescope_retracted + g.telescope_strokes[0] + g.telescope_strokes[1];
  const double v12 = SteadyVelocity(m(), d(), *crane_, 2, 1.0, {kLabStart.x_m, kLabStart.x_k, g.telescope_retracted});
  const double v34 = SteadyVelocity(m(), d(), *crane_, 2, 1.0, {kLabStart.x_m, kLabStart.x_k, stages12});
  std::printf("[ figures  ] out-stroke order %d %d %d %d; x_t velocity stages 1-2 %.4f, 3-4 %.4f m/s\n",
              out.order[0], out.order[1], out.order[2], out.order[3], v12, v34);
  EXPECT_GT(v34, 1.05 * v12);
  EXPECT_LT(v34, 1.35 * v12);
}

// 5b. Table 7's k_ff for the telescope is one number for a cylinder whose stage pairs move at two
// speeds: the model's mean velocity over the full stroke is the figure it matches (within 5% both
// ways), and that mean lies between the two pairs' steady velocities (docs/model.md).
TEST_F(Hydraulic, TelescopeFullStrokeMeanIsTable7) {
  const auto& g = crane_->geometry();
  const double stages12 = g.telescope_retracted + g.telescope_strokes[0] + g.telescope_strokes[1];
  const auto paper = PaperFeedforwardVelocity(2);
  for (double u : {1.0, -1.0}) {
    const auto run = MeasureTelescopeSequence(m(), d(), *crane_, u);
    ASSERT_TRUE(std::isfinite(run.stroke_mean_m_s)) << "u " << u << ": the stroke did not finish";
    const double v12 = std::abs(SteadyVelocity(
        m(), d(), *crane_, 2, u, {kLabStart.x_m, kLabStart.x_k, u > 0 ? g.telescope_retracted : stages12}));
    const double v34 = std::abs(
        SteadyVelocity(m(), d(), *crane_, 2, u, {kLabStart.x_m, kLabStart.x_k, u > 0 ? stages12 : g.TelescopeMax()}));
    const double p = u > 0 ? paper.out : paper.in;
    std::printf("[ figures  ] u %+.0f: full-stroke mean %.4f m/s (paper %.4f, %+.1f%%), stages 1-2 %.4f, 3-4 %.4f\n", u,
                run.stroke_mean_m_s, p, 100.0 * (run.stroke_mean_m_s - p) / p, v12, v34);
    EXPECT_NEAR(run.stroke_mean_m_s, p, 0.05 * p) << "u " << u;
    EXPECT_GT(run.stroke_mean_m_s, std::min(v12, v34)) << "u " << u;
    EXPECT_LT(run.stroke_mean_m_s, std::max(v12, v34)) << "u " << u;
  }
}

// 6. State lives in mjData: copies step identically, reset restores it.
TEST_F(Hydraulic, CopyDataStepsIdenticallyAndResetRestores) {
  auto fresh = MakeData(m());
  Rest(kLabStart);
  auto copy = MakeData(m());
  for (int a : acts()) d()->ctrl[a] = 0.7;
  Run(0.3);
  mj_copyData(copy.get(), m(), d());
  for (int i = 0; i < 1500; ++i) {
    const double u = i < 700 ? -1.0 : 0.4;
    for (mjData* x : {d(), copy.get()})
      for (int a : acts()) x->ctrl[a] = u;
    mj_step(m(), d());
    mj_step(m(), copy.get());
  }
  for (int i = 0; i < m()->na; ++i) EXPECT_EQ(d()->act[i], copy->act[i]) << i;
  for (int i = 0; i < m()->nq; ++i) EXPECT_EQ(d()->qpos[i], copy->qpos[i]) << i;
  mj_resetData(m(), d());
  for (int i = 0; i < m()->na; ++i) EXPECT_EQ(d()->act[i], fresh->act[i]) << i;
}

// Keyframes carry the hydraulic state: act is part of a key.
TEST_F(Hydraulic, KeyframeRestoresPressuresExactly) {
  Rest(kLabStart);
  for (int a : acts()) d()->ctrl[a] = 0.5;
  Run(1.0);
  // A model with one keyframe slot: the shipped one with an empty key added.
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "keyframe";
  std::filesystem::create_directories(dir);
  const std::filesystem::path mjcf = std::filesystem::path(DefaultModelPath()).parent_path();
  std::filesystem::copy_file(mjcf / "crane_structure.xml", dir / "crane_structure.xml",
                             std::filesystem::copy_options::overwrite_existing);
  std::ifstream in(DefaultModelPath());
  std::stringstream xml;
  xml << in.rdbuf();
  std::string text = xml.str();
  text.replace(text.rfind("</mujoco>"), 9, "<keyframe><key name='k'/></keyframe></mujoco>");
  std::ofstream((dir / "crane.xml").string()) << text;
  auto km = LoadModel((dir / "crane.xml").string());
  auto kd = MakeData(km.get());
  ASSERT_EQ(km->na, m()->na);
  mj_copyData(kd.get(), km.get(), d());
  mj_setKeyframe(km.get(), kd.get(), 0);
  std::vector<mjtNum> act(kd->act, kd->act + km->na), qpos(kd->qpos, kd->qpos + km->nq);
  for (int i = 0; i < 500; ++i) mj_step(km.get(), kd.get());
  EXPECT_NE(kd->act[2], act[2]);
  mj_resetDataKeyframe(km.get(), kd.get(), 0);
  for (int i = 0; i < km->na; ++i) EXPECT_EQ(kd->act[i], act[i]) << i;
  for (int i = 0; i < km->nq; ++i) EXPECT_EQ(kd->qpos[i], qpos[i]) << i;
}

// The plugin is the library: stepping hydraulics::StepCylinder by hand with
// the plugin's inputs reproduces the plugin's states exactly.
TEST_F(Hydraulic, PluginAdvancesTheLibrarysCircuit) {
  Rest(kLabStart);
  const auto& c = Circuit(0);
  const int adr = m()->actuator_actadr[acts()[0]];
  hydraulics::CircuitState x{d()->act[adr], d()->act[adr + 1], d()->act[adr + 2], d()->act[adr + 3]};
  const int dof = m()->jnt_dofadr[m()->actuator_trnid[2 * acts()[0]]];
  const auto& g = crane_->geometry();
  const double pin_retracted = g.main_range.reference_length + g.main_range.min_position;
  for (int i = 0; i < 500; ++i) {
    const double u = i < 250 ? 1.0 : -0.5;
    d()->ctrl[acts()[0]] = u;
    mj_step(m(), d());
    mj_forward(m(), d());
    const double pin = crane_->Reading(m(), d(), 0).position + g.main_range.reference_length;
    const double arm = 1.0 / *kinematics::JointAngleSlope(g.main.lengths, pin);
    hydraulics::StepCylinder(c, x, u, pin - pin_retracted, arm * d()->qvel[dof], m()->opt.timestep);
    ASSERT_NEAR(d()->act[adr + 2], x.p_a, 1e-6 * std::abs(x.p_a) + 1.0) << "step " << i;
    ASSERT_NEAR(d()->act[adr + 3], x.p_b, 1e-6 * std::abs(x.p_b) + 1.0) << "step " << i;
    x = {d()->act[adr], d()->act[adr + 1], d()->act[adr + 2], d()->act[adr + 3]};  // keep in lockstep
  }
}

// 8. Volume balance of the main cylinder's a-side over a lift and a stop:
// the valve's flow equals A_a dx/dt plus (V / beta) dp/dt within 1%.
TEST_F(Hydraulic, VolumeBalanceOfTheMainCylinder) {
  Rest(kLabStart);
  const auto& c = Circuit(0);
  const int adr = m()->actuator_actadr[acts()[0]];
  const auto& g = crane_->geometry();
  auto flow = [&] { return hydraulics::CylinderFlows(c, d()->act[adr], d()->act[adr + 2], d()->act[adr + 3]).a; };
  auto stroke = [&] { return crane_->Reading(m(), d(), 0).position - g.main_range.min_position; };
  double inflow = 0.0, compress = 0.0, q0 = flow(), s = stroke(), p = d()->act[adr + 2];
  const double s_start = s;
  const double h = m()->opt.timestep;
  for (int i = 0; i < 4000; ++i) {
    d()->ctrl[acts()[0]] = i < 3000 ? 0.8 : 0.0;
    mj_step(m(), d());
    mj_forward(m(), d());
    const double q1 = flow(), s1 = stroke(), p1 = d()->act[adr + 2];
    inflow += 0.5 * (q0 + q1) * h;
    const double v0 = c.cylinder.VolumeA(s), v1 = c.cylinder.VolumeA(s1);
    compress += 0.5 * (v0 / c.fluid.BulkModulus(p) + v1 / c.fluid.BulkModulus(p1)) * (p1 - p);
    q0 = q1, s = s1, p = p1;
  }
  const double displaced = c.cylinder.AreaA() * (s - s_start);
  std::printf("[ figures  ] a-side: inflow %.6e m^3, A dx %.6e, compression %.3e, balance error %+.3f%%\n", inflow,
              displaced, compress, 100.0 * (inflow - displaced - compress) / inflow);
  EXPECT_GT(s - s_start, 0.05);
  EXPECT_NEAR(inflow, displaced + compress, 0.01 * inflow);
}

// Hard cases: nothing blows up or turns NaN, the solver never warns, and the
// cylinders stay within their strokes.
class HardCase : public Hydraulic {
 protected:
  void ExpectSane(const char* what) {
    for (int i = 0; i < m()->na; ++i) ASSERT_TRUE(std::isfinite(d()->act[i])) << what;
    for (int i = 0; i < m()->nq; ++i) ASSERT_TRUE(std::isfinite(d()->qpos[i])) << what;
    for (int w = 0; w < mjNWARNING; ++w) EXPECT_EQ(d()->warning[w].number, 0) << what << " warning " << w;
    const auto& g = crane_->geometry();
    const auto mr = crane_->Reading(m(), d(), 0), kr = crane_->Reading(m(), d(), 1), tr = crane_->Reading(m(), d(), 2);
    EXPECT_GT(mr.position, g.main_range.min_position - 5e-3) << what;
    EXPECT_LT(mr.position, g.main_range.max_position + 5e-3) << what;
    EXPECT_GT(kr.position, g.knuckle_range.min_position - 5e-3) << what;
    EXPECT_LT(kr.position, g.knuckle_range.max_position + 5e-3) << what;
    EXPECT_GT(tr.position, g.telescope_retracted - 5e-3) << what;
    EXPECT_LT(tr.position, g.TelescopeMax() + 5e-3) << what;
    for (const auto& r : {mr, kr, tr}) {
      EXPECT_GE(r.p_a, Circuit(0).fluid.p_min) << what;
      EXPECT_LT(r.p_a, 400e5) << what;
      EXPECT_LT(r.p_b, 400e5) << what;
    }
  }
};

TEST_F(HardCase, FullCommandReversals) {
  Rest(kLabStart);
  for (int k = 0; k < 12; ++k) {
    for (int a : acts()) d()->ctrl[a] = k % 2 ? -1.0 : 1.0;
    Run(0.5);
    ExpectSane("reversal");
  }
}

TEST_F(HardCase, DrivenIntoTheEndStops) {
  Rest(kLabStart);
  for (double u : {1.0, -1.0}) {
    for (int a : acts()) d()->ctrl[a] = u;
    Run(40.0);  // long enough for every cylinder to reach its stop
    ExpectSane(u > 0 ? "extended stops" : "retracted stops");
  }
  // At the stop the pump's cut-off limits the pressure.
  EXPECT_LT(crane_->Reading(m(), d(), 0).p_b, 1.05 * Circuit(0).supply.max_pressure);
}

TEST_F(HardCase, PayloadDroppedFromTheHeldCrane) {
  Rest(kLabEnd);
  Run(0.5);
  crane_->SetPayload(m(), d(), 0.0);
  Run(10.0);
  ExpectSane("payload dropped");
}

}  // namespace
}  // namespace crane::sim
