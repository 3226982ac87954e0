// The plugins' contract with MuJoCo, on tiny inline models (one hinge and one
// crane.cylinder; the four telescope stages and crane.telescope alone), in
// the manner of MuJoCo's own plugin tests: actdim, mj_copyData, keyframes,
// mjd_transitionFD leaving the state alone, bad config naming the attribute.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "plugins/hydraulic_plugins.h"

namespace crane::plugins {
namespace {

const char* kCylinder = R"(
<mujoco>
  <compiler angle="radian"/>
  <option timestep="0.001"/>
  <custom>  <!-- the linkage of joint 'main' (plugins/plant_linkage.h) -->
    <numeric name="main_linkage" data="1.473 1.514 0.143 0.490 0.170 0.340 1.29973"/>
    <numeric name="main_linkage_base" data="-1.48353"/>
    <numeric name="main_cylinder" data="0.985 0.060 0.760"/>
  </custom>
  <extension>
    <plugin plugin="crane.cylinder">
      <instance name="c">
        <config key="linkage" value="main"/>
        <config key="bore" value="0.160"/>
        <config key="rod" value="0.100"/>
        <config key="rated_flow" value="6.66667e-4"/>
        <config key="deadband_out" value="0.24"/>
        <config key="deadband_in" value="-0.22"/>
        <config key="crack_pressure" value="250e5"/>
        <config key="pilot_ratio" value="8"/>
        <config key="bulk_liquid" value="1.6e9"/>
        <config key="air_fraction" value="0.005"/>
        <config key="supply_margin" value="20e5"/>
        <config key="supply_max" value="250e5"/>
        <config key="metering_dp" value="10e5"/>
        <config key="spool_omega" value="50"/>
        <config key="spool_zeta" value="0.8"/>
        <config key="cbv_dp" value="15e5"/>
        <config key="cbv_band" value="30e5"/>
        <config key="substeps" value="4"/>
        <config key="return_dp" value="10e5"/>
        <config key="cbv_flow" value="1.1666666666666668e-3"/>
        <config key="dead_volume_a" value="0.5e-3"/>
        <config key="dead_volume_b" value="0.5e-3"/>
        <config key="coulomb" value="2000"/>
        <config key="coulomb_velocity" value="5e-3"/>
        <config key="viscous" value="5000"/>
      </instance>
    </plugin>
  </extension>
  <worldbody>
    <body name="boom">
      <joint name="main" type="hinge" axis="0 -1 0" range="-0.866114 1.399528" damping="100"/>
      <geom type="capsule" fromto="0 0 0 3 0 0" size="0.1" mass="300"/>
    </body>
  </worldbody>
  <actuator>
    <plugin name="main" joint="main" instance="c" actdim="4" ctrlrange="-1 1"/>
  </actuator>
  <sensor>
    <plugin name="cylinder" instance="c"/>
  </sensor>
  <keyframe>
    <key name="raised" qpos="0.3" act="0 0 60e5 20e5"/>  <!-- act: spool, spool rate, p_a, p_b -->
  </keyframe>
</mujoco>)";

const char* kTelescope = R"(
<mujoco>
  <option timestep="0.001" gravity="0 0 0"/>
  <default><joint type="slide" axis="1 0 0" damping="50"/><geom type="box" size="0.5 0.1 0.1" mass="80"/></default>
  <extension>
    <plugin plugin="crane.telescope">
      <instance name="t">
        <config key="bore" value="0.070 0.070 0.070 0.070"/>
        <config key="rod" value="0.055 0.055 0.050 0.050"/>
        <config key="viscous" value="2000 2100 2200 2300"/>
        <config key="rated_flow" value="6.66667e-4"/>
        <config key="deadband_out" value="0.33"/>
        <config key="deadband_in" value="-0.33"/>
        <config key="crack_pressure" value="200e5"/>
        <config key="pilot_ratio" value="4"/>
        <config key="cbv_flow" value="1.166667e-3"/>
        <config key="return_dp" value="26.4e5"/>
        <config key="tip_site" value="tip"/>  <!-- x_t retracted: 2.5 m -->
        <config key="bulk_liquid" value="1.6e9"/>
        <config key="air_fraction" value="0.005"/>
        <config key="supply_margin" value="20e5"/>
        <config key="supply_max" value="250e5"/>
        <config key="metering_dp" value="10e5"/>
        <config key="spool_omega" value="50"/>
        <config key="spool_zeta" value="0.8"/>
        <config key="cbv_dp" value="15e5"/>
        <config key="cbv_band" value="30e5"/>
        <config key="substeps" value="4"/>
        <config key="line_volume_a" value="1.0e-3"/>
        <config key="line_volume_b" value="1.0e-3"/>
        <config key="recirculation_flow" value="1.1666666666666668e-3"/>
        <config key="recirculation_dp" value="10e5"/>
      </instance>
    </plugin>
  </extension>
  <worldbody>
    <body name="s1"><joint name="j1" range="0 1.885"/><geom/>
      <body name="s2"><joint name="j2" range="0 1.95"/><geom/>
        <body name="s3"><joint name="j3" range="0 2"/><geom/>
          <body name="s4"><joint name="j4" range="0 2.1"/><geom/><site name="tip" pos="2.5 0 0"/></body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <plugin joint="j1" instance="t" actdim="4" ctrlrange="-1 1"/>
    <plugin joint="j2" instance="t" actdim="0" ctrlrange="-1 1"/>
    <plugin joint="j3" instance="t" actdim="0" ctrlrange="-1 1"/>
    <plugin joint="j4" instance="t" actdim="0" ctrlrange="-1 1"/>
  </actuator>
  <sensor>
    <plugin name="telescope" instance="t"/>
  </sensor>
</mujoco>)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using Model = std::unique_ptr<mjModel, ModelDeleter>;
using Data = std::unique_ptr<mjData, DataDeleter>;

// Compiles `xml` (from memory); `error` gets MuJoCo's message when it fails.
Model Load(const std::string& xml, std::string* error = nullptr) {
  RegisterHydraulicPlugins();
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  mj_addBufferVFS(&vfs, "model.xml", xml.data(), static_cast<int>(xml.size()));
  char err[1000] = "";
  Model m(mj_loadXML("model.xml", &vfs, err, sizeof err));
  mj_deleteVFS(&vfs);
  if (error) *error = err;
  return m;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

// Everything of d that is state: what stepping from it depends on.
std::vector<mjtNum> State(const mjModel* m, const mjData* d) {
  const int spec = mjSTATE_FULLPHYSICS;
  std::vector<mjtNum> s(mj_stateSize(m, spec));
  mj_getState(m, d, s.data(), spec);
  return s;
}

TEST(InlineCylinder, ActdimSensorsAndMotion) {
  std::string error;
  Model m = Load(kCylinder, &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->nu, 1);
  EXPECT_EQ(m->na, 4);
  EXPECT_EQ(m->sensor_dim[0], 3);  // [position, p_a, p_b]
  Data d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->ctrl[0] = 0.8;  // past the deadband: extend
  const double q0 = d->qpos[0];
  for (int i = 0; i < 2000; ++i) mj_step(m.get(), d.get());
  EXPECT_GT(d->qpos[0], q0 + 0.01) << "the cylinder extends and lifts the boom";
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(d->sensordata[i]));
  EXPECT_GT(d->sensordata[1], 0.0);  // p_a [Pa]
}

TEST(InlineCylinder, CopyDataStepsIdenticallyAndKeyframeRestores) {
  Model m = Load(kCylinder);
  ASSERT_TRUE(m);
  Data a(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), a.get(), 0);
  const std::vector<mjtNum> key = State(m.get(), a.get());
  a->ctrl[0] = 0.6;
  for (int i = 0; i < 300; ++i) mj_step(m.get(), a.get());
  Data b(mj_copyData(nullptr, m.get(), a.get()));
  for (int i = 0; i < 300; ++i) {
    mj_step(m.get(), a.get());
    mj_step(m.get(), b.get());
  }
  EXPECT_EQ(State(m.get(), a.get()), State(m.get(), b.get())) << "a copy steps bit for bit like the original";
  mj_resetDataKeyframe(m.get(), a.get(), 0);
  EXPECT_EQ(State(m.get(), a.get()), key) << "the keyframe restores pressures and spool exactly";
}

TEST(InlineCylinder, TransitionFdLeavesTheStateAlone) {
  Model m = Load(kCylinder);
  ASSERT_TRUE(m);
  Data d(mj_makeData(m.get()));
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  d->ctrl[0] = 0.5;
  for (int i = 0; i < 200; ++i) mj_step(m.get(), d.get());
  const std::vector<mjtNum> before = State(m.get(), d.get());
  const int nx = 2 * m->nv + m->na;
  std::vector<mjtNum> A(nx * nx), B(nx * m->nu);
  mjd_transitionFD(m.get(), d.get(), 1e-6, 1, A.data(), B.data(), nullptr, nullptr);
  EXPECT_EQ(State(m.get(), d.get()), before) << "finite differences must leave act and the plugin state alone";
  for (double v : A) ASSERT_TRUE(std::isfinite(v));
  // The valve command moves the pressures: d p_a / d u is not zero.
  double db = 0;
  for (int i = 2 * m->nv; i < nx; ++i) db += std::abs(B[i * m->nu]);
  EXPECT_GT(db, 0.0);
  // And the pressures act on the joint: d qvel / d p_a is not zero (A is row-major, x = [qpos, qvel, act]).
  EXPECT_NE(A[m->nv * nx + 2 * m->nv + 2], 0.0);
}

TEST(InlineCylinder, BadConfigIsNamed) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {R"(value="0.160")", R"(value="0.16x")", "'bore' = '0.16x' is not a number"},
      {R"(<config key="rod" value="0.100"/>)", "", "missing required attribute 'rod'"},
      {R"(actdim="4")", R"(actdim="3")", "needs actdim=\"4\" (has 3)"},
      {R"(type="hinge")", R"(type="slide")", "hinge"},
      {R"(data="0.985 0.060 0.760")", R"(data="0.985 0.060")",
       "<numeric name=\"main_cylinder\"> has 2 values, needs 3"},
      {R"(data="0.985 0.060 0.760")", R"(data="0.985 0.760 0.060")", "the retracted stop below the extended one"},
      {R"(data="0.985 0.060 0.760")", R"(data="0.985 0.060 2.5")",
       "the main linkage cannot close at pin length 3.485 m"},
      {R"(data="1.473 1.514 0.143 0.490)", R"(data="1.473 1.514 0 0.490)", "length 3 = 0 m is not > 0"},
      {R"(<numeric name="main_linkage_base" data="-1.48353"/>)", "", "no <numeric name=\"main_linkage_base\">"},
      // Every plant number is the MJCF's: none has a fallback in C++.
      {R"(<config key="bulk_liquid" value="1.6e9"/>)", "", "instance 'c': missing required attribute 'bulk_liquid'"},
      {R"(<config key="spool_omega" value="50"/>)", "", "instance 'c': missing required attribute 'spool_omega'"},
      {R"(<config key="supply_margin" value="20e5"/>)", "", "instance 'c': missing required attribute 'supply_margin'"},
      {R"(<config key="coulomb" value="2000"/>)", "", "instance 'c': missing required attribute 'coulomb'"},
  };
  for (const auto& k : cases) {
    std::string error;
    const std::string xml =
        Replace(Replace(kCylinder, k.from, k.to), R"(<key name="raised" qpos="0.3" act="0 0 60e5 20e5"/>)", "");
    Model m = Load(xml, &error);
    EXPECT_FALSE(m) << k.to;
    EXPECT_NE(error.find(k.expect), std::string::npos) << "expected '" << k.expect << "' in: " << error;
  }
}

TEST(InlineTelescope, FourStagesOneCircuit) {
  std::string error;
  Model m = Load(kTelescope, &error);
  ASSERT_TRUE(m) << error;
  EXPECT_EQ(m->nu, 4);
  EXPECT_EQ(m->na, 4);  // one circuit state, on the first stage's actuator
  Data d(mj_makeData(m.get()));
  for (int i = 0; i < 4; ++i) d->ctrl[i] = 0.8;  // one valve: the same command on every stage
  for (int i = 0; i < 3000; ++i) mj_step(m.get(), d.get());
  double x = 0;
  for (int i = 0; i < 4; ++i) x += d->qpos[i];
  EXPECT_GT(x, 0.05) << "the telescope extends";
  mj_forward(m.get(), d.get());
  EXPECT_NEAR(d->sensordata[0], 2.5 + x, 1e-12) << "x_t: the retracted length plus every stage's stroke";
  Data c(mj_copyData(nullptr, m.get(), d.get()));
  for (int i = 0; i < 200; ++i) {
    mj_step(m.get(), d.get());
    mj_step(m.get(), c.get());
  }
  EXPECT_EQ(State(m.get(), d.get()), State(m.get(), c.get()));
  const std::vector<mjtNum> before = State(m.get(), d.get());
  const int nx = 2 * m->nv + m->na;
  std::vector<mjtNum> A(nx * nx), B(nx * m->nu);
  mjd_transitionFD(m.get(), d.get(), 1e-6, 1, A.data(), B.data(), nullptr, nullptr);
  EXPECT_EQ(State(m.get(), d.get()), before);
  std::string bad;
  EXPECT_FALSE(Load(Replace(kTelescope, R"(<plugin joint="j4" instance="t" actdim="0" ctrlrange="-1 1"/>)", ""), &bad));
  EXPECT_NE(bad.find("needs four actuators (one per stage), 3 reference it"), std::string::npos) << bad;
}

// The strokes are the stage joints' ranges and the zero the tip site's place: one source each.
TEST(InlineTelescope, StrokesAndZeroComeFromTheStructure) {
  struct Case {
    std::string from, to, expect;
  };
  const Case cases[] = {
      {R"(<joint name="j3" range="0 2"/>)", R"(<joint name="j3"/>)",
       "instance 't': joint 'j3' needs range=\"0 stroke\""},
      {R"(<site name="tip" pos="2.5 0 0"/>)", "", "instance 't': the model has no site named 'tip'"},
      {R"(<site name="tip" pos="2.5 0 0"/>)", R"(<site name="tip" pos="2.5 0 0.1"/>)",
       "site 'tip' must lie on the telescope's axis"},
      {R"(<config key="recirculation_dp" value="10e5"/>)", "",
       "instance 't': missing required attribute 'recirculation_dp'"},
      {R"(<config key="line_volume_b" value="1.0e-3"/>)", "",
       "instance 't': missing required attribute 'line_volume_b'"},
  };
  for (const auto& k : cases) {
    std::string error;
    EXPECT_FALSE(Load(Replace(kTelescope, k.from, k.to), &error)) << k.to;
    EXPECT_NE(error.find(k.expect), std::string::npos) << "expected '" << k.expect << "' in: " << error;
  }
  // The strokes the plugin integrates are the joints' (a stage on its stop at its range's end).
  Model m = Load(kTelescope);
  ASSERT_TRUE(m);
  Data d(mj_makeData(m.get()));
  const auto* p = TelescopeCircuitOf(m.get(), d.get(), 0);
  ASSERT_NE(p, nullptr);
  const double strokes[4] = {1.885, 1.95, 2.0, 2.1};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p->cylinders[i].stroke, strokes[i]) << "stage " << i + 1;
}

}  // namespace
}  // namespace crane::plugins
