#include "controller/kinematics/nominal.h"
#include "controller/kinematics/paper_paths.h"

#include <gtest/gtest.h>

#include <cmath>

namespace crane::kinematics {
namespace {

// The equations checked on the controller's nominal crane (controller/kinematics/nominal.h).
using controller::kKnuckleLinkage;
using controller::kKnucklePolynomial;
using controller::kLabPathEnd;
using controller::kLabPathStart;
using controller::kMainLinkage;
using controller::kSimPathEnd;
using controller::kSimPathStart;
using controller::kTable1;
using controller::NominalGeometry;

const CraneGeometry& G() { return NominalGeometry(); }

// Joint-angle ranges the strokes reach.
struct Ranges { double m_lo, m_hi, k_lo, k_hi; };
Ranges StrokeAngles() {
  const auto lo = CylindersToJoints(G(), {G().main_range.min_position, G().knuckle_range.min_position, 3});
  const auto hi = CylindersToJoints(G(), {G().main_range.max_position, G().knuckle_range.max_position, 3});
  return {lo->theta_m, hi->theta_m, lo->theta_k, hi->theta_k};
}

TEST(ForwardKinematics, HorizontalBoomsByHand) {
  // Both booms horizontal (Figure 7): x = -l1 + l3 + l5 + x_t, z = l2 + l4 - l6.
  const DhLengths d = kTable1;
  const auto t = ForwardKinematics(d, 0.0, 0.0, 2.0);
  EXPECT_NEAR(t.x, -0.25 + 2.4 + 2.429 + 2.0, 1e-12);
  EXPECT_NEAR(t.z, 1.569 + 0.07 - 0.093, 1e-12);
  // Main boom vertical, knuckle folded back to horizontal-forward again.
  const auto u = ForwardKinematics(d, M_PI / 2, -M_PI / 2, 1.0);
  EXPECT_NEAR(u.x, -0.25 - 0.07 + 2.429 + 1.0, 1e-12);
  EXPECT_NEAR(u.z, 1.569 + 2.4 - 0.093, 1e-12);
}

TEST(InverseKinematics, RecoversJointAnglesOverTheWorkspace) {
  const auto r = StrokeAngles();
  // IK is elbow-up: theta_k below atan2(B, A) (about +0.02 rad); stay 0.02 rad clear of that fold.
  const double k_hi = std::min(r.k_hi, -0.02);
  double worst = 0.0;
  int n = 0;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      for (int k = 0; k <= 8; ++k) {
        const double tm = r.m_lo + (r.m_hi - r.m_lo) * i / 20.0;
        const double tk = r.k_lo + (k_hi - r.k_lo) * j / 20.0;
        const double xt = G().telescope_retracted + (G().TelescopeMax() - G().telescope_retracted) * k / 8.0;
        const auto tip = ForwardKinematics(G().dh, tm, tk, xt);
        const auto q = InverseKinematics(G().dh, tip, xt);
        ASSERT_TRUE(q) << tm << " " << tk << " " << xt;
        worst = std::max({worst, std::abs(q->theta_m - tm), std::abs(q->theta_k - tk)});
        ++n;
      }
  EXPECT_LT(worst, 1e-9) << "over " << n << " poses";
}

TEST(InverseKinematics, OutOfReachIsEmpty) {
  EXPECT_FALSE(InverseKinematics(G().dh, {30.0, 1.0}, 2.0));
}

TEST(ActuatorKinematics, MainLinkageMatchesPaperChecks) {
  // shared/reference/paper-checks.md: theta_m from eq. 22-28 with offset 1.3015 rad.
  const double table[][2] = {{1.025, -0.996}, {1.175, -0.352}, {1.325, 0.095}, {1.475, 0.525}, {1.625, 0.986}};
  for (const auto& row : table) {
    const auto t = JointAngle(kMainLinkage, row[0]);
    ASSERT_TRUE(t);
    EXPECT_NEAR(*t + kMainLinkage.offset - 1.3015, row[1], 1.5e-3) << row[0];
  }
}

TEST(ActuatorKinematics, AssemblyAgreesWithEquation28) {
  for (const auto* layout : {&G().main, &G().knuckle}) {
    const auto& l = layout->lengths;
    const CylinderRange& r = layout == &G().main ? G().main_range : G().knuckle_range;
    for (int i = 0; i <= 100; ++i) {
      const double x = r.reference_length + r.min_position + (r.max_position - r.min_position) * i / 100.0;
      const auto p = Assemble(*layout, x);
      const auto t = JointAngle(l, x);
      ASSERT_TRUE(p && t) << x;
      EXPECT_NEAR(p->joint_angle, *t, 1e-12) << x;
      EXPECT_NEAR((p->R - p->P).norm(), x, 1e-12);
      EXPECT_NEAR((p->R - p->O).norm(), l.ld, 1e-12);
      EXPECT_NEAR((p->R - p->S).norm(), l.lf, 1e-12);
      EXPECT_NEAR((p->S - p->Q).norm(), l.lg, 1e-12);
      EXPECT_NEAR((p->O - p->Q).norm(), l.lc, 1e-12);
      EXPECT_NEAR((p->O - p->P).norm(), l.la, 1e-12);
    }
  }
}

TEST(ActuatorKinematics, ExactInverseRoundTrips) {
  const auto r = StrokeAngles();
  for (int i = 0; i <= 200; ++i) {
    const double tm = r.m_lo + (r.m_hi - r.m_lo) * i / 200.0;
    const double tk = r.k_lo + (r.k_hi - r.k_lo) * i / 200.0;
    const auto x = JointsToCylinders(G(), {tm, tk, 3.0}, InverseMethod::kExact);
    ASSERT_TRUE(x) << i;
    const auto q = CylindersToJoints(G(), *x);
    EXPECT_NEAR(q->theta_m, tm, 1e-12);
    EXPECT_NEAR(q->theta_k, tk, 1e-12);
  }
}

TEST(ActuatorKinematics, PolynomialInverseWithin2mmOfExact) {
  const auto r = StrokeAngles();
  double worst = 0.0;
  for (int i = 0; i <= 500; ++i) {
    const double tm = r.m_lo + (r.m_hi - r.m_lo) * i / 500.0;
    const double tk = r.k_lo + (r.k_hi - r.k_lo) * i / 500.0;
    const auto e = JointsToCylinders(G(), {tm, tk, 3.0}, InverseMethod::kExact);
    const auto p = JointsToCylinders(G(), {tm, tk, 3.0}, InverseMethod::kPolynomial);
    worst = std::max({worst, std::abs(e->x_m - p->x_m), std::abs(e->x_k - p->x_k)});
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_NEAR(PolynomialInverseMaxError(G(), 501), worst, 2e-4);
}

TEST(ActuatorKinematics, KnuckleLinkageReproducesTable4AtItsAnchors) {
  // Table 4's knuckle polynomial: 1.923 m at 0 rad, 1.62 m at -1 rad (paper-checks.md).
  EXPECT_NEAR(*JointAngle(kKnuckleLinkage, 1.923), 0.0, 2e-3);
  EXPECT_NEAR(*JointAngle(kKnuckleLinkage, PinLengthPolynomial(kKnucklePolynomial, -1.0)), -1.0, 2e-3);
}

TEST(Coordinates, LaboratoryStartIsSimulationStart) {
  // The chosen reference lengths put section 7's start on section 6's.
  EXPECT_NEAR(MainPinLength(G(), 0.395), 1.38, 1e-9);
  EXPECT_NEAR(KnucklePinLength(G(), 0.6151), 1.8, 2e-4);
  // Both paths lie inside the strokes.
  for (const CylinderPositions& x : {kLabPathStart, kLabPathEnd, kSimPathStart, kSimPathEnd}) {
    EXPECT_EQ(CheckStroke(G(), x), "");
  }
}

TEST(Coordinates, OutOfStrokeNamesTheValue) {
  EXPECT_NE(CheckStroke(G(), {1.38, 0.6, 3.0}).find("x_m = 1.38"), std::string::npos);
  EXPECT_NE(CheckStroke(G(), {0.4, 0.0, 3.0}).find("x_k = 0"), std::string::npos);
  EXPECT_NE(CheckStroke(G(), {0.4, 0.6, 0.5}).find("x_t = 0.5"), std::string::npos);
  EXPECT_NE(CheckStroke(G(), {NAN, 0.6, 3.0}).find("x_m"), std::string::npos);
}

TEST(Telescope, SequenceFillsStagesInOrder) {
  const auto s = TelescopeSequence(G(), G().telescope_retracted + 2.5);
  EXPECT_DOUBLE_EQ(s[0], 1.885);
  EXPECT_NEAR(s[1], 2.5 - 1.885, 1e-12);
  EXPECT_EQ(s[2], 0.0);
  EXPECT_EQ(s[3], 0.0);
  const auto full = TelescopeSequence(G(), G().TelescopeMax());
  EXPECT_NEAR(full[0] + full[1] + full[2] + full[3], 7.935, 1e-12);
}

}  // namespace
}  // namespace crane::kinematics
