#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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
  const auto g = CheckGeometry(m(), d(), *crane_, 7);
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
  const auto defl = StaticDeflection(m(), d(), *crane_, kLabEnd, 581.0);
  EXPECT_NEAR(-defl.dz * 1000.0, 56.8, 0.05 * 56.8);
  // The payload is restored afterwards.
  EXPECT_DOUBLE_EQ(m()->body_mass[crane_->payload_body()], 581.0);
}

TEST_F(CraneModel, DeflectionScalesWithPayload) {
  const auto full = StaticDeflection(m(), d(), *crane_, kLabEnd, 581.0);
  const auto half = StaticDeflection(m(), d(), *crane_, kLabEnd, 290.5);
  EXPECT_NEAR(half.dz / full.dz, 0.5, 0.02);  // nearly linear spring, small angles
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
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/crane.xml"), std::string::npos) << e.what();
  }
}

TEST(ModelLoading, MalformedXmlGivesMujocosMessage) {
  const std::string path = ::testing::TempDir() + "/malformed.xml";
  std::ofstream(path) << "<mujoco><worldbody><body name='a'><geom type='box'/></worldbody></mujoco>";
  try {
    LoadModel(path);
    FAIL();
  } catch (const ModelError& e) {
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
    Crane c(m.get());
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'column'"), std::string::npos) << e.what();
  }
}

TEST_F(CraneModel, NegativePayloadIsRejected) {
  EXPECT_THROW(crane_->SetPayload(m(), d(), -1.0), ModelError);
}

}  // namespace
}  // namespace crane::sim
