// The control law against hand-computed cases (no MuJoCo): the static compensator, payload
// adaptation, the pressure model, a step that allocates nothing (the integral: integral_test.cc).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <new>

#include "controller/compensator/static_compensator.h"
#include "controller/deflection_controller.h"
#include "controller/estimator/estimator.h"
#include "controller/filter/tip_frequency.h"
#include "controller/kinematics/paper_paths.h"

#include "tests/alloc_counter.h"
#include "tests/small_network.h"

namespace crane::controller {
namespace {

using test::SmallNetwork;

TEST(StaticCompensator, MovesTheUnloadedTipByMinusTheEstimate) {
  // An estimator that says "0 in x, -50 mm in z" everywhere: all weights zero,
  // output range [-0.05, -0.05 + 1e-9] gives s_y at its mid-point.
  Network n;
  n.y_min << -1e-9, -0.05 - 1e-9;
  n.y_max << 1e-9, -0.05 + 1e-9;
  const DeflectionEstimator e(n, {});
  const auto& g = controller::NominalGeometry();
  const StaticCompensator c(g, e);
  const kinematics::CylinderPositions ref = controller::kLabPathEnd;
  const auto r = c.Modify(ref);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.modified.x_t, ref.x_t);
  const auto tip = *kinematics::TipOf(g, ref), aimed = *kinematics::TipOf(g, r.modified);
  EXPECT_NEAR(aimed.x - tip.x, 0.0, 1e-6);
  EXPECT_NEAR(aimed.z - tip.z, 0.05, 1e-6);
  // The paper's polynomials give nearly the same within their 0.42 mm.
  const StaticCompensator p(g, e, InverseActuator::kPolynomial);
  EXPECT_NEAR(p.Modify(ref).modified.x_m, r.modified.x_m, 1e-3);
}

// A payload model with p0 = 100 bar and p1 = 130 bar everywhere (581 kg).
PayloadModel FlatPayloadModel() {
  PayloadModel pm;
  pm.payload_kg = 581.0;
  pm.area_ratio = 0.609375;
  pm.x_max = Eigen::Vector3d(1, 1, 5);
  pm.unloaded(0) = 100.0;
  pm.loaded(0) = 130.0;
  return pm;
}

// HoldPayloadScale opens the adaptation's loop: the held scale is applied as given, whatever the
// estimate; NaN closes it again and the scale moves from there at payload_rate toward the target.
TEST(Controller, HoldPayloadScaleOpensTheAdaptationLoop) {
  // p_L 130 bar is 581 kg: target 1.
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = false;
  DeflectionController c(cfg, controller::NominalGeometry(), &e);
  c.SetPath(Trajectory({0.4869, 0.6161, 2.015}, {0.4869, 0.6161, 2.015}, 0.5, 1.0));
  CraneState s;
  s.position = {0.4869, 0.6161, 2.015};
  s.p_a = {130e5 + 0.609375 * 10e5, 116e5, 1e5};
  s.p_b = {10e5, 10e5, 10e5};
  double t = 0.0;
  auto step = [&]() {
    s.time = t;
    t += 0.01;
    return c.Step(s);
  };
  for (int k = 0; k < 300; ++k) step();  // rests: the scale is the target
  EXPECT_NEAR(step().payload_scale, 1.0, 1e-9);
  c.HoldPayloadScale(0.4);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(step().payload_scale, 0.4);
  EXPECT_NEAR(step().payload_target, 1.0, 1e-9) << "the estimate goes on while the loop is open";
  c.HoldPayloadScale(NAN);
  const double first = step().payload_scale;
  EXPECT_NEAR(first, 0.4 + cfg.payload_rate * kControlPeriod, 1e-12) << "from the held scale, rate-limited";
  for (int k = 0; k < 700; ++k) step();
  EXPECT_NEAR(step().payload_scale, 1.0, 1e-9);
}

// The stiffness adaptation (beyond the paper, docs/controller.md "Drift after calibration"): a
// load pressure ringing in the excitation window at a frequency whose square is 1 / 1.1 of the
// calibration's (the mode's compliance +10%, half of which is static: static_share 0.5) scales the
// static compensation's estimate by (1.1 - 0.5) / 0.5 = 1.2; the same
// frequency shift from a heavier payload (the mode's mass, not its compliance) scales it by 1; no
// ringing leaves the estimator as trained. Within the window nothing else acts: the static
// compensation is not faded in, u_comp is 0, and the main valve gets its pulse.
TEST(Controller, StiffnessAdaptationScalesTheEstimateByTheIdentifiedCompliance) {
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  const kinematics::CylinderPositions x{0.4869, 0.6161, 2.015};
  const double prior = EstimatedTipFrequency(x.x_t);
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = true;
  cfg.stiffness.enabled = true;
  cfg.stiffness.reference_ratio = 0.97;  // the calibrated crane rang at 0.97 x eq. 54
  cfg.stiffness.structure_mass_kg = 1000.0;
  cfg.stiffness.static_share = 0.5;
  ControllerConfig plain = cfg;
  plain.stiffness.enabled = false;
  // Runs `adapted` and `plain` side by side for 9 s on p_L = 100 + 30 m / 581 bar (FlatPayloadModel)
  // plus, from 1 s, a ringing of 8 bar at omega (zeta 0.03; none if omega is 0). Returns the
  // adapted controller's last output; `ratio` the adapted one's estimate over the plain one's.
  auto run = [&](double payload, double omega, double& ratio) {
    DeflectionController a(cfg, controller::NominalGeometry(), &e), b(plain, controller::NominalGeometry(), &e);
    a.SetPath(Trajectory({x.x_m, x.x_k, x.x_t}, {x.x_m, x.x_k, x.x_t}, 20.0, 1.0));
    b.SetPath(Trajectory({x.x_m, x.x_k, x.x_t}, {x.x_m, x.x_k, x.x_t}, 20.0, 1.0));
    CraneState s;
    s.position = {x.x_m, x.x_k, x.x_t};
    s.p_b = {10e5, 10e5, 10e5};
    ControllerOutput out;
    for (int k = 0; k < 900; ++k) {
      s.time = k * 0.01;
      const double t = s.time - 1.0;
      const double ring = omega > 0 && t > 0 ? 8.0 * std::exp(-0.03 * omega * t) * std::sin(omega * t) : 0.0;
      s.p_a = {(100.0 + 30.0 * payload / 581.0 + ring) * 1e5 + 0.609375 * 10e5, 116e5, 1e5};
      out = a.Step(s);
      const auto& o = b.Step(s);
      if (cfg.position_control && s.time < cfg.stiffness.window_s) {
        EXPECT_EQ(out.u_comp, 0.0) << s.time;
        EXPECT_EQ(out.modified_reference[0], out.reference[0]) << s.time;
        EXPECT_EQ(out.stiffness_scale, 1.0) << s.time;
      }
      if (!cfg.position_control) {  // the adaptation inert: step for step the plain controller
        EXPECT_EQ(out.modified_reference, o.modified_reference) << s.time;
        EXPECT_EQ(out.command.u, o.command.u) << s.time;
      }
      if (s.time >= 0.5 && s.time < 0.6) {
        if (cfg.position_control) {
          EXPECT_GT(out.command.u[0], 0.5) << "the pulse";
        } else {
          EXPECT_EQ(out.command.u[0], 0.0) << "no pulse without the position loops";
        }
      }
      ratio = out.delta.y() / o.delta.y();
    }
    std::printf("[ figures  ] payload %.0f kg, omega %.4f: ratio %.5f (%d periods), scale %.5f\n", payload, omega,
                a.stiffness().ratio(), a.stiffness().periods(), out.stiffness_scale);
    return out;
  };
  double ratio = 0.0;
  // The mode's compliance +10% at the estimator's payload: omega^2 / 1.1.
  auto o = run(581.0, 0.97 * prior / std::sqrt(1.1), ratio);
  EXPECT_NEAR(o.stiffness_scale, 1.2, 0.01);
  EXPECT_NEAR(ratio, o.stiffness_scale, 1e-9) << "the estimate, as applied, carries the scale";
  EXPECT_NE(o.modified_reference[0], o.reference[0]) << "faded in after the window";
  // 700 kg on the calibrated compliance: omega^2 (1000 + 581) / (1000 + 700).
  o = run(700.0, 0.97 * prior * std::sqrt(1581.0 / 1700.0), ratio);
  EXPECT_NEAR(o.stiffness_scale, 1.0, 0.005);
  EXPECT_NEAR(o.payload_scale, 700.0 / 581.0, 1e-3);
  // Nothing rings: the estimator as trained, exactly.
  o = run(581.0, 0.0, ratio);
  EXPECT_EQ(o.stiffness_scale, 1.0);
  EXPECT_NEAR(ratio, 1.0, 1e-12);
  // Without the position loops the static compensation does nothing, so neither does the
  // adaptation: no pulse (it would move an open-loop boom for good), no scale, no window: every step
  // the plain controller's.
  cfg.position_control = plain.position_control = false;
  o = run(581.0, 0.97 * prior / std::sqrt(1.1), ratio);
  EXPECT_EQ(o.stiffness_scale, 1.0);
  EXPECT_NEAR(ratio, 1.0, 1e-12);
}

// The dynamic compensator during a motion (beyond the paper, docs/controller.md "During the motion"):
// the load pressure follows the payload model's static load pressure as the telescope retracts, a
// ramp of r = -2 bar/s, plus a ringing at the bandpass centre. The paper's bandpass turns the ramp
// into a steady -2 r / omega_f, so u_comp = k_pL 2 r / omega_f... with the pressure model the ramp
// is gone and the ringing passes as before.
TEST(Controller, PressureModelTakesTheMotionsLoadPressureRampOutOfUComp) {
  PayloadModel pm = FlatPayloadModel();
  pm.loaded(3) = 20.0;  // p1 = 130 + 20 u_t bar: the static load pressure depends on the telescope
  const DeflectionEstimator e(SmallNetwork(), {}, pm);
  const double ratio = pm.area_ratio;
  auto run = [&](bool model, double ringing_bar) {
    ControllerConfig cfg;
    cfg.static_compensation = cfg.dynamic_compensation = true;
    cfg.payload_adaptation = false;  // scale 1: the model's p1
    cfg.dynamic_pressure_model = model;
    cfg.dynamic_acceleration_model = false;  // the positions here do not follow the fade-in (the next test)
    DeflectionController c(cfg, controller::NominalGeometry(), &e);
    // x_t 4.0 -> 2.0 m over 20 s at constant speed (0.1 m/s): u_t falls 0.04 per s, p1 0.8 bar/s.
    c.SetPath(Trajectory({0.45, 0.62, 4.0}, {0.45, 0.62, 4.0}, 0.0, 1.0));
    CraneState s;
    double worst = 0.0, mean = 0.0, expected = 0.0;
    const double r = -20.0 * 0.1 * 2.0 / (pm.x_max(2) - pm.x_min(2));  // dp1/dt [bar/s]: 20 bar per unit u_t
    int n = 0;
    for (int k = 0; k <= 1500; ++k) {
      s.time = k * 0.01;
      s.position = {0.45, 0.62, 4.0 - 0.1 * s.time};
      const double p_l = pm.LoadPressure({s.position[0], s.position[1], s.position[2]}, pm.payload_kg) +
                         ringing_bar * std::sin(6.0 * s.time);
      s.p_b = {10e5, 10e5, 10e5};
      s.p_a = {p_l * 1e5 + ratio * 10e5, 116e5, 1e5};
      const auto& o = c.Step(s);
      if (s.time >= 5.0) {
        worst = std::max(worst, std::abs(o.u_comp)), mean += o.u_comp, ++n;
        expected += -cfg.k_pl * 2.0 * r / o.omega_f;  // the steady bandpass of the ramp, at this omega_f
      }
    }
    return std::array<double, 3>{worst, mean / n, expected / n};
  };
  const auto paper = run(false, 0.0), ours = run(true, 0.0);
  // The paper's: the bandpass of a ramp settles to 2 r / omega_f (omega_f moves slowly with x_t).
  EXPECT_NEAR(paper[1], paper[2], 0.05 * std::abs(paper[2]));
  EXPECT_GT(paper[0], 2e-3);
  EXPECT_LT(ours[0], 1e-9) << "the model's own load pressure leaves no u_comp";
  // A ringing of 5 bar at 6 rad/s: the same u_comp with and without the model (it is linear).
  const auto paper_ring = run(false, 5.0), ours_ring = run(true, 5.0);
  EXPECT_GT(ours_ring[0], 0.05);
  EXPECT_NEAR(ours_ring[0], paper_ring[0], std::abs(paper[1]) + 1e-3);
}

// The dynamic compensator in the static compensation's fade-in (beyond the paper, docs/controller.md
// "The fade-in's lift"): the fade-in lifts the tip 50 mm in 2 s (minimum jerk), and the load
// pressure of a crane that follows it grows as if gravity were g + a. Without the acceleration
// model the bandpass takes the lift for the mode and u_comp moves the main valve; with it the lift
// leaves almost nothing, a load pressure that does not grow leaves what the lift did (the model's
// term is there and has the lift's sign), and a ringing passes as before.
TEST(Controller, AccelerationModelTakesTheFadeInsLiftOutOfUComp) {
  Network n;  // 50 mm down everywhere
  n.y_min << -1e-9, -0.05 - 1e-9;
  n.y_max << 1e-9, -0.05 + 1e-9;
  const PayloadModel pm = FlatPayloadModel();
  const DeflectionEstimator e(n, {}, pm);
  const auto& g = controller::NominalGeometry();
  const kinematics::CylinderPositions ref = controller::kLabPathEnd;
  const kinematics::CylinderPositions to = StaticCompensator(g, e).Modify(ref).modified;
  const double lift = kinematics::TipOf(g, to)->z - kinematics::TipOf(g, ref)->z;
  ASSERT_NEAR(lift, 0.05, 1e-6);
  auto worst = [&](bool model, bool pressure_grows, double ringing_bar) {
    ControllerConfig cfg;
    cfg.static_compensation = cfg.dynamic_compensation = true;
    cfg.payload_adaptation = false;  // scale 1
    cfg.dynamic_acceleration_model = model;
    DeflectionController c(cfg, g, &e);
    c.SetPath(Trajectory({ref.x_m, ref.x_k, ref.x_t}, {ref.x_m, ref.x_k, ref.x_t}, 10.0, 1.0));
    const double period = cfg.static_fade_in_s;
    CraneState s;
    double most = 0.0;
    for (int k = 0; k <= 400; ++k) {
      s.time = k * 0.01;
      const double tau = std::min(s.time / period, 1.0);
      const double fade = tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
      const double accel = tau < 1.0 ? lift * (60.0 * tau - 180.0 * tau * tau + 120.0 * tau * tau * tau) /
                                           (period * period)
                                     : 0.0;
      s.position = {ref.x_m + fade * (to.x_m - ref.x_m), ref.x_k + fade * (to.x_k - ref.x_k), ref.x_t};
      const double p_l = pm.LoadPressure({s.position[0], s.position[1], s.position[2]}, pm.payload_kg) *
                             (1.0 + (pressure_grows ? accel / kGravity : 0.0)) +
                         ringing_bar * std::sin(6.0 * s.time);
      s.p_b = {10e5, 10e5, 10e5};
      s.p_a = {p_l * 1e5 + pm.area_ratio * 10e5, 116e5, 1e5};
      most = std::max(most, std::abs(c.Step(s).u_comp));
    }
    return most;
  };
  const double paper = worst(false, true, 0.0), ours = worst(true, true, 0.0);
  std::printf("[ figures  ] the fade-in's lift: |u_comp| up to %.5f without the model, %.5f with it\n", paper, ours);
  EXPECT_GT(paper, 5e-3) << "130 bar x 1.4% of g through the bandpass";
  EXPECT_LT(ours, 0.1 * paper) << "the second difference is a step late: 0.01 s x the jerk, 5% of the peak";
  EXPECT_NEAR(worst(true, false, 0.0), paper, 0.1 * paper) << "the model's term, alone";
  EXPECT_LT(worst(false, false, 0.0), 1e-9) << "a pressure that does not grow: nothing, without the model";
  EXPECT_NEAR(worst(true, true, 5.0), worst(false, false, 5.0), paper) << "a ringing passes";
  EXPECT_GT(worst(true, true, 5.0), 0.05);
}

// A path set elsewhere makes the reference jump, which is no acceleration of the load: the
// model's acceleration is bounded (0.1 g), so the jump does not throw u_comp to its limit.
TEST(Controller, AReferenceThatJumpsDoesNotKickTheMainValve) {
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  ControllerConfig cfg;
  cfg.static_compensation = cfg.dynamic_compensation = true;
  cfg.payload_adaptation = false;
  DeflectionController c(cfg, controller::NominalGeometry(), &e);
  const kinematics::CylinderPositions x = controller::kLabPathEnd;
  c.SetPath(Trajectory({x.x_m, x.x_k, x.x_t}, {x.x_m, x.x_k, x.x_t}, 0.0, 1.0));
  CraneState s;
  s.position = {x.x_m, x.x_k, x.x_t};
  s.p_a = {130e5 + 0.609375 * 10e5, 116e5, 1e5};
  s.p_b = {10e5, 10e5, 10e5};
  double most = 0.0;
  for (int k = 0; k <= 600; ++k) {
    s.time = k * 0.01;
    if (k == 400) c.SetPath(Trajectory({x.x_m, x.x_k + 0.01, x.x_t}, {x.x_m, x.x_k + 0.01, x.x_t}, 0.0, 1.0));
    const auto& o = c.Step(s);
    if (k >= 400) most = std::max(most, std::abs(o.u_comp));
  }
  std::printf("[ figures  ] the knuckle's reference 10 mm elsewhere in one step: |u_comp| up to %.5f\n", most);
  // The jump's second differences, +-0.1 g for a step each, through the bandpass: 0.038 for ~0.1 s
  // (unbounded, 100 m/s^2 and 1300 bar: u_comp_limit's 0.5).
  EXPECT_LT(most, 0.05);
}

TEST(Controller, StepAllocatesNothingAndBlocksSwitchIndependently) {
  const auto& g = controller::NominalGeometry();
  // A payload model, so that the adaptation's path runs too.
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  ControllerConfig cfg;
  cfg.static_compensation = cfg.dynamic_compensation = true;
  ASSERT_TRUE(cfg.payload_adaptation) << "the default: its step allocates nothing either";
  cfg.frequency_identification = true;  // its step allocates nothing either
  DeflectionController c(cfg, g, &e);
  c.SetPath(Trajectory({0.395, 0.6151, 4.168}, {0.4869, 0.6161, 2.015}, 0.5, 20.0));
  CraneState s;
  s.position = {0.395, 0.6151, 4.168};
  s.p_a = {130e5, 116e5, 1e5};
  s.p_b = {10e5, 10e5, 10e5};
  const long before = g_allocations;
  for (int k = 0; k < 3000; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = c.Step(s);
    for (double u : o.command.u) ASSERT_TRUE(u >= -1.0 && u <= 1.0);
  }
  EXPECT_EQ(g_allocations - before, 0) << "allocations in 3000 steps";
  EXPECT_GT(c.Step(s).frequency_updates, 0) << "the identification's update path ran in those steps";

  // Everything off: nothing commanded.
  ControllerConfig off;
  off.position_control = false;
  DeflectionController quiet(off, g, nullptr);
  for (int k = 0; k < 100; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = quiet.Step(s);
    EXPECT_EQ(o.command.u[0], 0.0);
    EXPECT_EQ(o.command.u[1], 0.0);
    EXPECT_EQ(o.command.u[2], 0.0);
  }
  // Dynamic only: the main valve moves, the others do not.
  off.dynamic_compensation = true;
  DeflectionController dyn(off, g, nullptr);
  double most = 0;
  for (int k = 0; k < 300; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = dyn.Step(s);
    most = std::max(most, std::abs(o.command.u[0]));
    EXPECT_EQ(o.command.u[1], 0.0);
    EXPECT_EQ(o.command.u[2], 0.0);
    EXPECT_EQ(o.u_ff[0], 0.0);
  }
  EXPECT_GT(most, 0.2);  // 5 bar at the centre frequency: k_pL 0.02 x 5 = 0.1 before eq. 66
  // Static compensation without an estimator is a setup error.
  ControllerConfig bad;
  bad.static_compensation = true;
  EXPECT_THROW(DeflectionController(bad, g, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace crane::controller
