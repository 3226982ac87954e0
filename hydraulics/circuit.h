// The two hydraulic circuits of the crane, as plain functions of a small
// state so that MuJoCo plugins, tests and analyses share one model:
//  - CylinderCircuit: one cylinder, its pressure-compensated directional valve
//    and a counterbalance valve on the a-side (main and knuckle, Figure 2);
//  - TelescopeCircuit: the four telescopic cylinders of Table 5, a-sides and
//    b-sides each in parallel, one directional valve and the recirculating
//    counterbalance valve of Figures 19-20.
// Sign convention: positive command, opening and velocity extend.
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

struct CylinderCircuitParams {
  Fluid fluid;
  LoadSensingSupply supply;
  DirectionalValveParams valve;
  CounterbalanceParams counterbalance;  // on the a-side
  CylinderParams cylinder;
  double tank_pressure = 0.0;  // [Pa]
  int substeps = 4;            // pressure sub-steps per step
};

// Valve flows at pressures p_a, p_b for the state's spool.
Flows CylinderFlows(const CylinderCircuitParams& c, double spool, double p_a, double p_b);

// Advances the state over dt [s] with command u [-1, 1], the piston at s [m]
// from the retracted stop moving at v [m/s] (both at the end of the step).
void StepCylinder(const CylinderCircuitParams& c, CircuitState& x, double u, double s, double v, double dt);

// Piston force [N], extending positive: pressures minus friction.
double CylinderForce(const CylinderCircuitParams& c, const CircuitState& x, double v);

// The state that holds `force` [N] at rest with the valve closed and the
// b-side at p_b [Pa].
CircuitState CylinderRestState(const CylinderCircuitParams& c, double force, double p_b);

// Table 5 row: diameters [m] and stroke h [m] of one telescopic cylinder.
struct TelescopicCylinder {
  double outer_tube_inner = 0.0;   // D_i,o: the bore, a-side area eq. 63
  double middle_tube_outer = 0.0;  // D_o,m: the rod, b-side area eq. 64
  double stroke = 0.0;             // h
  double viscous = 0.0;            // [N s/m]
  double AreaA() const;
  double AreaB() const;
};

struct TelescopeCircuitParams {
  Fluid fluid;
  LoadSensingSupply supply;
  DirectionalValveParams valve;
  CounterbalanceParams counterbalance;  // on the a-side, piloted by the b-line
  double recirculation_flow = 70.0 / 60000.0;  // b-side to a-side path in out-stroke, at recirculation_dp [m^3/s]
  double recirculation_dp = 10e5;              // [Pa]
  std::array<TelescopicCylinder, 4> cylinders;
  double line_volume_a = 0.0;  // a-line and the cylinders' a-side dead volumes [m^3]
  double line_volume_b = 0.0;  // b-line and b-side dead volumes [m^3]
  double tank_pressure = 0.0;
  int substeps = 4;
};

Flows TelescopeFlows(const TelescopeCircuitParams& c, double spool, double p_a, double p_b);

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
