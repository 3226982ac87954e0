#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "controller/filter/tip_frequency.h"
#include "controller/kinematics/paper_paths.h"
#include "sim/analysis.h"
#include "sim/model.h"
#include "tests/crane_fixture.h"

namespace crane::sim {
namespace {

using kinematics::CylinderPositions;
using testing::kLabEnd;
using testing::kLabStart;

class CraneModel : public testing::CraneFixture {};

TEST_F(CraneModel, TipMatchesAnalyticForwardKinematics) {
  const auto g = CheckGeometry(m(), d(), *crane_, controller::NominalGeometry(), 7);
  EXPECT_EQ(g.poses, 343);
  EXPECT_LT(g.fk_max_error, 1e-4);  // 0.1 mm
  // With the linkage bodies placed by the kinematics, the MJCF's pins meet.
  EXPECT_LT(g.pin_max_mismatch, 1e-5);
}

TEST_F(CraneModel, DrawnLinkagesMeetAtThePinsWhileTheCraneMoves) {
  // The linkages are mocap bodies placed from the boom angles; follow a motion.
  SolveStatic(m(), d(), *crane_, kLabStart);
  HoldWithActuators(m(), d(), *crane_);
  d()->ctrl[crane_->actuators()[0]] = 1.0;
  d()->ctrl[crane_->actuators()[1]] = -1.0;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    mj_step(m(), d());
    if (i % 100 == 0) {
      crane_->PoseLinkages(m(), d());
      worst = std::max(worst, crane_->PinMismatch(m(), d()));
    }
  }
  EXPECT_LT(worst, 1e-5);
}

TEST_F(CraneModel, StaticDeflectionAtLabEndMatchesPaper) {
  const auto defl = SolveEquilibriumDeflection(m(), d(), *crane_, kLabEnd, 581.0);
  EXPECT_NEAR(defl.z_mm, 56.8, 0.05 * 56.8);  // positive: the tip sinks (metrics/deflection.h)
  // The payload is restored afterwards.
  EXPECT_DOUBLE_EQ(m()->body_mass[crane_->payload_body()], 581.0);
}

TEST_F(CraneModel, DeflectionScalesWithPayload) {
  const auto full = SolveEquilibriumDeflection(m(), d(), *crane_, kLabEnd, 581.0);
  const auto half = SolveEquilibriumDeflection(m(), d(), *crane_, kLabEnd, 290.5);
  EXPECT_NEAR(half.z_mm / full.z_mm, 0.5, 0.02);  // nearly linear spring, small angles
}

TEST_F(CraneModel, FirstVerticalModeFollowsEquation54) {
  for (double xt = 2.9; xt <= 4.6 + 1e-9; xt += 0.1) {
    const auto mode = FirstVerticalMode(m(), d(), *crane_, {kLabStart.x_m, kLabStart.x_k, xt});
    const double paper = controller::EstimatedTipFrequency(xt);
    EXPECT_NEAR(mode.omega, paper, 0.10 * paper) << "x_t = " << xt;
    EXPECT_GT(mode.damping_ratio, 0.0);
    EXPECT_LT(mode.damping_ratio, 0.1);
  }
}

TEST_F(CraneModel, HeldPoseStaysPutAndRingsAtTheLinearizedFrequency) {
  const CylinderPositions x{kLabStart.x_m, kLabStart.x_k, 3.288};
  const auto mode = FirstVerticalMode(m(), d(), *crane_, x);
  // FirstVerticalMode leaves the state held at equilibrium: simulate it.
  mj_forward(m(), d());
  const double z0 = crane_->Tip(d()).z;
  for (int i = 0; i < 1000; ++i) mj_step(m(), d());
  EXPECT_NEAR(crane_->Tip(d()).z, z0, 1e-4) << "the held state is not an equilibrium";

  // Lift the payload briefly (the laboratory's load impulse) and time the ringing.
  const int b = crane_->payload_body();
  const double h = m()->opt.timestep;
  std::vector<double> z;
  for (int i = 0; i < static_cast<int>(10.0 / h); ++i) {
    d()->xfrc_applied[6 * b + 2] = i * h < 0.1 ? 4000.0 : 0.0;
    mj_step(m(), d());
    if (i * h > 1.0) z.push_back(crane_->Tip(d()).z);
  }
  double mean = 0;
  for (double v : z) mean += v / z.size();
  std::vector<double> crossings;
  for (std::size_t i = 1; i < z.size(); ++i)
    if ((z[i - 1] - mean) < 0 && (z[i] - mean) >= 0)
      crossings.push_back((i - 1 + (mean - z[i - 1]) / (z[i] - z[i - 1])) * h);
  ASSERT_GE(crossings.size(), 5u);
  const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
  const double omega_d = mode.omega * std::sqrt(1 - mode.damping_ratio * mode.damping_ratio);
  EXPECT_NEAR(2 * M_PI / period, omega_d, 0.03 * omega_d);
}

TEST(ModelLoading, MissingFileNamesIt) {
  try {
    LoadModel("/nonexistent/crane.xml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/crane.xml"), std::string::npos) << e.what();
  }
}

TEST(ModelLoading, MalformedXmlGivesMujocosMessage) {
  const std::string path = ::testing::TempDir() + "/malformed.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name='a'><geom type='box'/></worldbody></mujoco>";
  try {
    LoadModel(path);
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("cannot load the model:"), std::string::npos) << what;
    EXPECT_GT(what.size(), path.size() + 30) << what;  // MuJoCo's own message follows
  }
}

TEST(ModelLoading, NotACraneNamesTheMissingPart) {
  const std::string path = ::testing::TempDir() + "/box.xml";
  std::ofstream(path) << "<mujoco><worldbody><body><joint name='main'/><geom size='0.1'/></body></worldbody></mujoco>";
  auto m = LoadModel(path);
  try {
    sim::CraneModel c(m.get());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'column'"), std::string::npos) << e.what();
  }
}

TEST_F(CraneModel, NegativePayloadIsRejected) {
  EXPECT_THROW(crane_->SetPayload(m(), d(), -1.0), InputError);
}

// The plant is the MJCF's, the controller's crane its own: a copy of the
// model with the main linkage's rocker (l_d, O to R in Figure 8) 1% longer
// moves the simulated tip for the same cylinder position, the plugin's
// position sensor agrees with sim::CraneModel on the edited linkage, and the
// controller's kinematics stay as they were.
TEST(PlantApartFromController, LongerRockerMovesThePlantNotTheController) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "longer_rocker";
  fs::create_directories(dir);
  const fs::path mjcf = fs::path(DefaultModelPath()).parent_path();
  fs::copy_file(mjcf / "crane.xml", dir / "crane.xml", fs::copy_options::overwrite_existing);
  std::ifstream in(mjcf / "crane_structure.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string xml = text.str();
  const std::string stock = R"(<numeric name="main_linkage" data="1.473 1.514 0.143 0.490 )";
  const auto at = xml.find(stock);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, stock.size(), R"(<numeric name="main_linkage" data="1.473 1.514 0.143 0.4949 )");
  std::ofstream(dir / "crane_structure.xml") << xml;

  const auto nominal = controller::NominalGeometry();
  const auto x = kLabStart;
  auto tip_of = [&](const std::string& path, double* sensor, double* ld) {
    auto m = LoadModel(path);
    auto d = MakeData(m.get());
    const sim::CraneModel c(m.get());
    *ld = c.geometry().main.lengths.ld;
    c.SetPose(m.get(), d.get(), x, 0.0);
    mj_forward(m.get(), d.get());
    *sensor = c.Reading(m.get(), d.get(), 0).position;
    return c.Tip(d.get());
  };
  double sensor_stock, sensor_long, ld_stock, ld_long;
  const auto a = tip_of(DefaultModelPath(), &sensor_stock, &ld_stock);
  const auto b = tip_of((dir / "crane.xml").string(), &sensor_long, &ld_long);
  EXPECT_DOUBLE_EQ(ld_stock, 0.490);
  EXPECT_DOUBLE_EQ(ld_long, 0.4949);
  // The plugin reads the same linkage as sim::CraneModel: the pose set for x_m reads back as x_m.
  EXPECT_NEAR(sensor_stock, x.x_m, 1e-9);
  EXPECT_NEAR(sensor_long, x.x_m, 1e-9);
  // The same cylinder position puts the tip elsewhere (31.5 mm at the lab path's start).
  EXPECT_GT(std::hypot(b.x - a.x, b.z - a.z), 5e-3) << "moved " << std::hypot(b.x - a.x, b.z - a.z) << " m";
  // The controller's belief is untouched: same numbers, same tip for x.
  EXPECT_DOUBLE_EQ(controller::NominalGeometry().main.lengths.ld, 0.490);
  const auto t0 = kinematics::TipOf(nominal, x), t1 = kinematics::TipOf(controller::NominalGeometry(), x);
  ASSERT_TRUE(t0 && t1);
  EXPECT_EQ(t0->x, t1->x);
  EXPECT_EQ(t0->z, t1->z);
  // And the stock plant is the controller's nominal crane, to the tracker's precision.
  EXPECT_LT(std::hypot(a.x - t0->x, a.z - t0->z), 1e-4);
}

// The shipped plant is the crane the controller believes in: every number
// the MJCF gives equals the controller's nominal one.
TEST(PlantApartFromController, ShippedPlantIsTheNominalCrane) {
  auto m = LoadModel(DefaultModelPath());
  const auto p = PlantGeometry(m.get());
  const auto& n = controller::NominalGeometry();
  const double dh_p[] = {p.dh.l1, p.dh.l2, p.dh.l3, p.dh.l4, p.dh.l5, p.dh.l6};
  const double dh_n[] = {n.dh.l1, n.dh.l2, n.dh.l3, n.dh.l4, n.dh.l5, n.dh.l6};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(dh_p[i], dh_n[i], 1e-12) << "l" << i + 1;
  for (const auto& [a, b] : {std::pair{p.main, n.main}, std::pair{p.knuckle, n.knuckle}}) {
    const double la[] = {a.lengths.la, a.lengths.lb, a.lengths.lc,    a.lengths.ld,
                         a.lengths.lf, a.lengths.lg, a.lengths.offset};
    const double lb[] = {b.lengths.la, b.lengths.lb, b.lengths.lc,    b.lengths.ld,
                         b.lengths.lf, b.lengths.lg, b.lengths.offset};
    for (int i = 0; i < 7; ++i) EXPECT_EQ(la[i], lb[i]) << i;
    EXPECT_NEAR(a.joint.x(), b.joint.x(), 1e-12);
    EXPECT_NEAR(a.joint.y(), b.joint.y(), 1e-12);
    EXPECT_NEAR(a.base_direction, b.base_direction, 1e-12);
  }
  for (const auto& [a, b] : {std::pair{p.main_range, n.main_range}, std::pair{p.knuckle_range, n.knuckle_range}}) {
    EXPECT_EQ(a.reference_length, b.reference_length);
    EXPECT_EQ(a.min_position, b.min_position);
    EXPECT_EQ(a.max_position, b.max_position);
  }
  EXPECT_NEAR(p.telescope_retracted, n.telescope_retracted, 1e-12);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(p.telescope_strokes[i], n.telescope_strokes[i]) << "stage " << i + 1;
}

}  // namespace
}  // namespace crane::sim
