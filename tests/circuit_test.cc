// The hydraulics library's circuits on their own (no MuJoCo): the telescope's stages as
// cylinders, the analytic pressure Jacobian against central differences, a cylinder circuit's
// step, hold and volume balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hydraulics/circuit.h"
#include "hydraulics/orifice.h"
#include "tests/hydraulics_params.h"

namespace crane::hydraulics {
namespace {

using namespace test;  // the MJCF's circuits

// One cylinder type for both circuits: the telescope's volumes are its lines'
// plus each stage's, its force the pressures on the stage's areas minus its friction.
TEST(TelescopeCircuit, StagesAreCylinders) {
  const TelescopeCircuitParams c = TelescopeCircuit();
  const std::array<double, 4> s = {0.3, 1.0, 0.0, 2.5};  // the last past its stroke
  double va = c.line_volume_a, vb = c.line_volume_b;
  for (int i = 0; i < 4; ++i) {
    va += c.cylinders[i].VolumeA(s[i]);
    vb += c.cylinders[i].VolumeB(s[i]);
  }
  EXPECT_DOUBLE_EQ(TelescopeVolumeA(c, s), va);
  EXPECT_DOUBLE_EQ(TelescopeVolumeB(c, s), vb);
  EXPECT_NEAR(TelescopeVolumeA(c, s), 1e-3 + 3.84845e-3 * (0.3 + 1.0 + 2.1), 1e-8);  // A_a 3.848e-3 m^2 (eq. 63)
  CircuitState x;
  x.p_a = 100e5;
  x.p_b = 90e5;
  EXPECT_NEAR(TelescopeForce(c, x, 2, 0.1), 100e5 * 3.848e-3 - 90e5 * 1.963e-3 - 2200.0 * 0.1, 1e3);
  EXPECT_DOUBLE_EQ(TelescopeForce(c, x, 2, 0.1),
                   x.p_a * c.cylinders[2].AreaA() - x.p_b * c.cylinders[2].AreaB() - c.cylinders[2].Friction(0.1));
}

// The pressure sub-steps' Jacobian is analytic: against central differences
// of the same rates at states that cover every branch: neutral, just past
// both deadband edges, partial and full openings, the recirculation path
// ramping in; loads far from and near the compensator's corner and the supply
// cut-off; near zero drop across the meter-out edge and the recirculation
// path; the counterbalance valve shut, just cracking, within its band and
// fully open; chambers near the vapour floor, where beta changes fastest;
// pistons at rest and moving. Kinks (a check valve at zero drop, the pilot's
// max(p, 0)) and the C1 corners (smoothstep's ends, the rounded minima) are
// kept 20 Pa or more from every state, 20 times the step.
struct JacobianStats {
  int states = 0, pilot = 0;
  double worst = 0.0;  // largest error relative to the tolerance
};

template <class RatesFn>
void CheckJacobian(RatesFn&& rates, double spool, double p_a, double p_b, JacobianStats& st, const std::string& what) {
  const double h = 1.0;  // [Pa]
  const PressureRates r = rates(spool, p_a, p_b);
  const PressureRates a_hi = rates(spool, p_a + h, p_b), a_lo = rates(spool, p_a - h, p_b);
  const PressureRates b_hi = rates(spool, p_a, p_b + h), b_lo = rates(spool, p_a, p_b - h);
  const double fd[4] = {(a_hi.a - a_lo.a) / (2 * h), (b_hi.a - b_lo.a) / (2 * h), (a_hi.b - a_lo.b) / (2 * h),
                        (b_hi.b - b_lo.b) / (2 * h)};
  const double an[4] = {r.a_a, r.a_b, r.b_a, r.b_b};
  const char* names[4] = {"d(dp_a/dt)/dp_a", "d(dp_a/dt)/dp_b", "d(dp_b/dt)/dp_a", "d(dp_b/dt)/dp_b"};
  // 1e-6 relative, and a floor for the round-off of the differences (1e-13 of the rates per Pa of step).
  for (int i = 0; i < 4; ++i) {
    const double row_rate = i < 2 ? std::abs(r.a) + std::abs(a_hi.a) : std::abs(r.b) + std::abs(b_hi.b);
    const double tol = 1e-6 * std::abs(fd[i]) + 1e-13 * row_rate / h + 1e-9;
    st.worst = std::max(st.worst, std::abs(an[i] - fd[i]) / tol);
    EXPECT_NEAR(an[i], fd[i], tol) << what << ": " << names[i] << " at spool " << spool << ", p_a " << p_a
                                   << ", p_b " << p_b;
  }
  ++st.states;
  if (std::abs(fd[1]) > 1e-3) ++st.pilot;  // the counterbalance valve's pilot (the only a-b coupling in-stroke)
}

// True if a kink or a C1 corner of the flows lies within 20 Pa of (p_a, p_b).
bool NearCorner(const CounterbalanceParams& cbv, const LoadSensingSupply& s, double metering_dp, double p_a,
                double p_b) {
  const double tol = 20.0;
  if (std::abs(p_b) < tol) return true;  // the pilot's max(p, 0)
  const double drive = p_a + cbv.pilot_ratio * std::max(p_b, 0.0) - cbv.crack_pressure;
  if (std::abs(drive) < tol * (1.0 + cbv.pilot_ratio) ||
      std::abs(drive - cbv.opening_band) < tol * (1.0 + cbv.pilot_ratio))
    return true;  // smoothstep's ends
  for (double load : {p_a, p_b}) {
    if (std::abs(load) < tol) return true;  // the supply's max(p, 0)
    const double demand = std::max(load, 0.0) + s.margin - s.max_pressure;
    if (std::abs(std::abs(demand) - 2e5) < tol) return true;  // the cut-off's rounded corner
    const double available = s.Pressure(load) - load - metering_dp;
    const double w = std::min(2e5, 0.5 * metering_dp);
    if (std::abs(std::abs(available) - w) < 2 * tol) return true;  // the compensator's corner
    if (std::abs(available + metering_dp) < 2 * tol) return true;  // the load-holding check valve
  }
  return false;
}

std::vector<std::pair<double, double>> PressurePairs(const CounterbalanceParams& cbv, const LoadSensingSupply& s,
                                                      double metering_dp) {
  // Far from any corner, near zero drop to tank (25 Pa), near the vapour floor.
  const std::vector<double> p = {-0.93e5, -0.5e5, -25.0, 25.0, 0.3e5, 2e5, 10e5, 50e5, 133e5, 200e5};
  std::vector<std::pair<double, double>> out;
  for (double a : p)
    for (double b : p) out.emplace_back(a, b);
  // Counterbalance valve: shut just below crack, cracking, within the band, fully open.
  for (double pilot : {5e5, 20e5, 40e5}) {
    for (double d : {-5e5, -50.0, 50.0, 0.3 * cbv.opening_band, 0.97 * cbv.opening_band, cbv.opening_band + 50.0}) {
      out.emplace_back(cbv.crack_pressure - cbv.pilot_ratio * pilot + d, pilot);
    }
  }
  // Meter-in near the cut-off: supply corner, compensator corner, last of the drop (either side fed).
  for (double load :
       {s.max_pressure - s.margin - 1e5, s.max_pressure - s.margin + 1.5e5, s.max_pressure - metering_dp - 1e5,
        s.max_pressure - metering_dp + 0.5e5, s.max_pressure - 3e5, s.max_pressure - 0.5e5, s.max_pressure + 1e5}) {
    out.emplace_back(load, 10e5);
    out.emplace_back(30e5, load);
  }
  // Recirculation path (telescope out-stroke): b just above a, within the laminar region, far above; b below a.
  for (double d : {-1e4, 30.0, 300.0, 0.3e5, 2e5, 10e5}) out.emplace_back(100e5, 100e5 + d);
  return out;
}

TEST(PressureJacobian, AnalyticMatchesCentralDifferences) {
  const CylinderCircuitParams main = MainCircuit();
  const TelescopeCircuitParams tele = TelescopeCircuit();
  const auto& vm = main.valve;
  const auto& vt = tele.valve;
  const std::vector<double> main_spools = {0.0,  vm.deadband_out + 1e-3, vm.deadband_out + 0.02, 0.6, 1.0,
                                           vm.deadband_in - 1e-3, vm.deadband_in - 0.05, -0.6, -1.0};
  // Telescope: also the recirculation path's ramp (opening < 0.05).
  const std::vector<double> tele_spools = {0.0,
                                           vt.deadband_out + 1e-3,
                                           vt.deadband_out + 0.02 * (1.0 - vt.deadband_out),
                                           0.6,
                                           1.0,
                                           vt.deadband_in - 1e-3,
                                           -0.6,
                                           -1.0};
  // A low supply margin (11 bar, near the metering drop) puts the cut-off's
  // corner inside the compensator's: the supply's own slope then matters.
  const CylinderCircuitParams low_margin = [&] {
    CylinderCircuitParams c = main;
    c.supply.margin = 11e5;
    return c;
  }();
  JacobianStats sm, stt;
  for (double v : {0.0, 0.03, -0.05}) {
    for (const CylinderCircuitParams* c : {&main, &low_margin}) {
      for (double spool : main_spools) {
        for (auto [pa, pb] : PressurePairs(c->counterbalance, c->supply, vm.metering_dp)) {
          if (NearCorner(c->counterbalance, c->supply, vm.metering_dp, pa, pb)) continue;
          CheckJacobian([&](double u, double a, double b) { return CylinderPressureRates(*c, u, a, b, 0.3, v); }, spool,
                        pa, pb, sm, "main, v " + std::to_string(v) + ", margin " + std::to_string(c->supply.margin));
        }
      }
    }
    const std::array<double, 4> s = {0.5, 0.2, 0.0, 0.0}, vel = {v, 0.5 * v, 0.0, 0.0};
    for (double spool : tele_spools) {
      for (auto [pa, pb] : PressurePairs(tele.counterbalance, tele.supply, vt.metering_dp)) {
        if (NearCorner(tele.counterbalance, tele.supply, vt.metering_dp, pa, pb) || std::abs(pb - pa) < 20.0) {
          continue;  // and the recirculation path's check valve
        }
        CheckJacobian([&](double u, double a, double b) { return TelescopePressureRates(tele, u, a, b, s, vel); },
                      spool, pa, pb, stt, "telescope, v " + std::to_string(v));
      }
    }
  }
  std::printf("[ figures  ] Jacobian: %d + %d states, worst error %.3f of the tolerance\n", sm.states, stt.states,
              std::max(sm.worst, stt.worst));
  EXPECT_GT(sm.states, 2000);
  EXPECT_GT(stt.states, 2000);
  // The states did reach the counterbalance valve's band (the pilot coupling).
  EXPECT_GT(sm.pilot, 50);
  EXPECT_GT(stt.pilot, 50);
}

// With the spool in its overlap the ports are blocked and the chambers only
// follow the piston: StepCylinder/StepTelescope take one step instead of
// `substeps` when the estimated difference is within blocked_tolerance
// (1e-3 Pa). Against the always sub-stepped scheme (tolerance 0), at held
// loads from near tank to the cut-off and piston speeds 1e-6 to 0.1 m/s: the
// difference stays within the tolerance, and the one step is taken where the
// oil is stiff and the piston slow (at rest, as a held crane is).
TEST(CylinderCircuit, BlockedPortsTakeOneStepWithinTheTolerance) {
  const CylinderCircuitParams c = MainCircuit();
  CylinderCircuitParams always = c;
  always.blocked_tolerance = 0.0;
  int whole = 0, states = 0;
  double worst = 0.0;
  for (double p_a : {2e5, 10e5, 133e5, 240e5}) {
    for (double p_b : {-0.5e5, 10e5, 50e5}) {
      for (double v : {-0.1, -0.01, -1e-3, -1e-4, -1e-6, 1e-6, 1e-5, 1e-4, 1e-3, 0.01, 0.1}) {
        CircuitState x;
        x.p_a = p_a;
        x.p_b = p_b;
        CircuitState ref = x;
        StepCylinder(c, x, 0.0, 0.3, v, 1e-3);
        StepCylinder(always, ref, 0.0, 0.3, v, 1e-3);
        ASSERT_EQ(x.spool, 0.0);
        const double d = std::max(std::abs(x.p_a - ref.p_a), std::abs(x.p_b - ref.p_b));
        worst = std::max(worst, d);
        EXPECT_LE(d, 1.5 * c.blocked_tolerance) << p_a << " " << p_b << " " << v;
        ++states;
        if (d != 0.0) ++whole;  // bit-identical when sub-stepped (the same arithmetic)
      }
    }
  }
  std::printf("[ figures  ] blocked ports: one step at %d of %d states, largest difference %.2e Pa\n", whole, states,
              worst);
  EXPECT_GT(whole, states / 4);
  // A held crane: the a-side at its holding pressure, the b-side at 10 bar, the piston still.
  CircuitState held;
  held.p_a = 133e5;
  held.p_b = 10e5;
  CircuitState ref = held;
  StepCylinder(c, held, 0.0, 0.3, 1e-6, 1e-3);
  StepCylinder(always, ref, 0.0, 0.3, 1e-6, 1e-3);
  EXPECT_NE(held.p_a, ref.p_a);  // took the one step
  EXPECT_NEAR(held.p_a, ref.p_a, 1e-6);
}

TEST(CylinderCircuit, HeldLoadDoesNotMoveTheOil) {
  CylinderCircuitParams c = Circuit();
  c.cylinder = MainCircuit().cylinder;
  CircuitState x = CylinderRestState(c, 150e3, 10e5);
  const CircuitState x0 = x;
  for (int i = 0; i < 1000; ++i) StepCylinder(c, x, 0.0, 0.3, 0.0, 1e-3);
  EXPECT_DOUBLE_EQ(x.p_a, x0.p_a);
  EXPECT_DOUBLE_EQ(x.p_b, x0.p_b);
  EXPECT_NEAR(CylinderForce(c, x, 0.0), 150e3, 1e-6);
}

// A cylinder pushing a mass against gravity, integrated with the library
// alone: the oil's volume balance holds through the integration.
TEST(CylinderCircuit, VolumeBalanceOfAMassLift) {
  CylinderCircuitParams c = Circuit();
  c.cylinder = MainCircuit().cylinder;
  const double mass = 15000.0, g = 9.81, dt = 1e-3;
  CircuitState x = CylinderRestState(c, mass * g, 10e5);
  double s = 0.2, v = 0.0, inflow = 0.0, compress = 0.0;
  const double s0 = s;
  for (int i = 0; i < 3000; ++i) {
    const double u = i < 2000 ? 1.0 : 0.0;
    const double pa0 = x.p_a;
    const double qa0 = CylinderFlows(c, x.spool, x.p_a, x.p_b).a;
    v += dt * (CylinderForce(c, x, v) - mass * g) / mass;
    s += dt * v;
    StepCylinder(c, x, u, s, v, dt);
    const double qa1 = CylinderFlows(c, x.spool, x.p_a, x.p_b).a;
    inflow += 0.5 * (qa0 + qa1) * dt;
    const double vol = c.cylinder.VolumeA(s);
    compress += 0.5 * (vol / c.fluid.BulkModulus(pa0) + vol / c.fluid.BulkModulus(x.p_a)) * (x.p_a - pa0);
  }
  const double displaced = c.cylinder.AreaA() * (s - s0);
  EXPECT_GT(displaced, 0.05 * c.cylinder.AreaA());  // it lifted 5 cm or more
  EXPECT_NEAR(inflow, displaced + compress, 0.01 * inflow);
  EXPECT_NEAR(s - s0, 2.0 * c.valve.rated_flow / c.cylinder.AreaA(), 0.05 * (s - s0));
}

}  // namespace
}  // namespace crane::hydraulics
