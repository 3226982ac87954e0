// The two hydraulic circuits of the crane, as plain functions of a small
// state so that MuJoCo plugins, tests and analyses share one model:
//  - CylinderCircuit: one cylinder, its pressure-compensated directional valve
//    and a counterbalance valve on the a-side (main and knuckle, Figure 2);
//  - TelescopeCircuit: the four telescopic cylinders of Table 5, a-sides and
//    b-sides each in parallel, one directional valve and the recirculating
//    counterbalance valve of Figures 19-20.
// Sign convention: positive command, opening and velocity extend.
//
// Schematic (one function; the telescope has four cylinders on the two lines
// and a recirculation path b -> a through a check valve in out-stroke):
//
//                  piston      rod
//                   side       side
//                 _____________________
//                |    a     |     b    |
//   cylinder     |  (p_a)   |----(p_b)-------- rod
//                |_____^____|_____^____|
//                      |          |
//   counterbalance    [CBV] <--- pilot: the b-line (opens on p_a + ratio p_b > crack)
//                      |          |
//                     _|__________|_
//   directional      |  P->A B->T   |   pressure compensated, deadband (overlap)
//   valve            |  P->B A->T   |
//                    |___|______|___|
//                        |      |
//                   LS pump    tank     (supply = load + margin, cut-off)
//
// Components: load-sensing supply, pressure compensator and metering edge,
// meter-out edge, counterbalance valve (check in, piloted out), cylinder(s)
// (CylinderParams), oil with entrained air (Fluid).
// States (CircuitState, in mjData.act in this order):
//   - x[0]: spool -- directional valve spool position [-1, 1]
//   - x[1]: spool_rate -- its rate [1/s]
//   - x[2]: p_a -- a-side (piston side) gauge pressure [Pa]
//   - x[3]: p_b -- b-side (rod side) gauge pressure [Pa]
// Equations:
//   spool'' = w^2 (u - spool) - 2 z w spool'                 (SpoolStep)
//   p_a' = beta(p_a) / V_a(s) (Q_a(spool, p_a, p_b) - A_a v)
//   p_b' = beta(p_b) / V_b(s) (Q_b(spool, p_a, p_b) + A_b v)
//   F = p_a A_a - p_b A_b - friction(v)
// Integration: the spool semi-implicitly (sub-steps of w h <= 0.01), then `substeps`
// linearly implicit (Rosenbrock-Euler) steps of (p_a, p_b): (I - h J) dp = h f
// (one step with the ports blocked when that is within blocked_tolerance),
// with the analytic Jacobian J = d(p_a', p_b')/d(p_a, p_b) (PressureRates):
// the valves' flow derivatives (FlowJacobian: metering edge with supply and
// compensator, meter-out edge, counterbalance valve and its pilot,
// recirculation path) scaled by beta / V, plus beta'(p) / V (Q - dV/dt) on
// the diagonal. tests/circuit_test.cc checks J against central differences.
// References: the lumped-volume pressure equation (Watton, "Fluid Power
// Systems", 1989), as in Chrono's ChHydraulicActuator; docs/model.md,
// "Hydraulics", for every value.
#pragma once

#include <array>

#include "hydraulics/cylinder.h"
#include "hydraulics/fluid.h"
#include "hydraulics/valve.h"

namespace crane::hydraulics {

// Integrable state; the plugins keep it in mjData.act in this order.
struct CircuitState {
  double spool = 0.0;       // [-1, 1]
  double spool_rate = 0.0;  // [1/s]
  double p_a = 0.0;         // a-side gauge pressure [Pa]
  double p_b = 0.0;         // b-side gauge pressure [Pa]
};
inline constexpr int kCircuitStateSize = 4;

// Flows into the a- and b-side volumes from the valves [m^3/s].
struct Flows {
  double a = 0.0;
  double b = 0.0;
};

// Their Jacobian [m^3/(s Pa)]: a_a = d(Flows::a)/d(p_a), a_b = d(Flows::a)/d(p_b), ...
struct FlowJacobian {
  double a_a = 0.0, a_b = 0.0;
  double b_a = 0.0, b_b = 0.0;
};

// Right-hand side of the chamber pressures, dp/dt = beta(p) / V (Q(p) - dV/dt)
// [Pa/s], and its Jacobian [1/s]: the valves' (FlowJacobian scaled by
// beta / V) plus the bulk modulus' pressure dependence, beta'(p) / V (Q - dV/dt),
// on the diagonal. The pressure sub-steps solve (I - h J) dp = h f with it.
struct PressureRates {
  double a = 0.0, b = 0.0;  // dp_a/dt, dp_b/dt [Pa/s]
  double a_a = 0.0, a_b = 0.0;  // d(dp_a/dt)/dp_a, d(dp_a/dt)/dp_b [1/s]
  double b_a = 0.0, b_b = 0.0;  // d(dp_b/dt)/dp_a, d(dp_b/dt)/dp_b [1/s]
};

struct CylinderCircuitParams {
  Fluid fluid;
  LoadSensingSupply supply;
  DirectionalValveParams valve;
  CounterbalanceParams counterbalance;  // on the a-side
  CylinderParams cylinder;
  double tank_pressure = 0.0;  // [Pa]
  int substeps = 4;            // pressure sub-steps per step
  // With the ports blocked (spool in its overlap), one step instead of
  // `substeps` when the estimated difference is within this [Pa]; 0: always
  // sub-step (circuit.cc, PressureSubsteps).
  double blocked_tolerance = 1e-3;
};

// Valve flows at pressures p_a, p_b for the state's spool.
// With jac, also their analytic Jacobian (valve metering with supply and
// compensator, meter-out edge, counterbalance valve with its pilot).
Flows CylinderFlows(const CylinderCircuitParams& c, double spool, double p_a, double p_b,
                    FlowJacobian* jac = nullptr);

// The pressure rates and their Jacobian the sub-steps use, the piston at s [m] moving at v [m/s].
PressureRates CylinderPressureRates(const CylinderCircuitParams& c, double spool, double p_a, double p_b, double s,
                                    double v);

// Advances the state over dt [s] with command u [-1, 1], the piston at s [m]
// from the retracted stop moving at v [m/s] (both at the end of the step).
void StepCylinder(const CylinderCircuitParams& c, CircuitState& x, double u, double s, double v, double dt);

// Piston force [N], extending positive: pressures minus friction.
double CylinderForce(const CylinderCircuitParams& c, const CircuitState& x, double v);

// The state that holds `force` [N] at rest with the valve closed and the
// b-side at p_b [Pa].
CircuitState CylinderRestState(const CylinderCircuitParams& c, double force, double p_b);

struct TelescopeCircuitParams {
  Fluid fluid;
  LoadSensingSupply supply;
  DirectionalValveParams valve;
  CounterbalanceParams counterbalance;  // on the a-side, piloted by the b-line
  double recirculation_flow = kFromMjcf;  // b-side to a-side path in out-stroke, at recirculation_dp [m^3/s]
  double recirculation_dp = kFromMjcf;    // [Pa]
  // Table 5, stages 1-4 (bore D_i,o, rod D_o,m, stroke h; viscous friction
  // of section 5). Their dead volumes add to the lines' (zero in the crane:
  // the line volumes below include them); Coulomb friction zero (the joints').
  std::array<CylinderParams, 4> cylinders;
  double line_volume_a = 0.0;  // a-line and the cylinders' a-side dead volumes [m^3]
  double line_volume_b = 0.0;  // b-line and b-side dead volumes [m^3]
  double tank_pressure = 0.0;
  int substeps = 4;
  double blocked_tolerance = 1e-3;  // as CylinderCircuitParams' [Pa]
};

// With jac, also their analytic Jacobian (as CylinderFlows, plus the recirculation path).
Flows TelescopeFlows(const TelescopeCircuitParams& c, double spool, double p_a, double p_b,
                     FlowJacobian* jac = nullptr);

// The same for the telescope, stage extensions s [m] and velocities v [m/s].
PressureRates TelescopePressureRates(const TelescopeCircuitParams& c, double spool, double p_a, double p_b,
                                     const std::array<double, 4>& s, const std::array<double, 4>& v);

// s, v: each stage's extension [m] and velocity [m/s] at the end of the step.
void StepTelescope(const TelescopeCircuitParams& c, CircuitState& x, double u, const std::array<double, 4>& s,
                   const std::array<double, 4>& v, double dt);

// Force on stage i [N], extending positive.
double TelescopeForce(const TelescopeCircuitParams& c, const CircuitState& x, int i, double v);

// Chamber volumes [m^3] for the extensions s.
double TelescopeVolumeA(const TelescopeCircuitParams& c, const std::array<double, 4>& s);
double TelescopeVolumeB(const TelescopeCircuitParams& c, const std::array<double, 4>& s);

// Rest state holding force_on_stage [N] on stage `stage` with the valve closed and p_b given.
CircuitState TelescopeRestState(const TelescopeCircuitParams& c, int stage, double force, double p_b);

}  // namespace crane::hydraulics
