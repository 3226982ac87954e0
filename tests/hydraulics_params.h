// The hydraulics tests' circuits: the shipped MJCF's values (mjcf/crane.xml, docs/model.md). The
// library has none of its own (kFromMjcf), so each test states the ones it runs on.
#pragma once

#include "hydraulics/circuit.h"

namespace crane::hydraulics::test {

inline Fluid Oil() {
  Fluid f;
  f.bulk_liquid = 1.6e9;
  f.air_fraction = 0.005;
  return f;
}
inline LoadSensingSupply Supply() {
  LoadSensingSupply s;
  s.margin = 20e5;
  s.max_pressure = 250e5;
  return s;
}
// A 40 L/min section without overlap.
inline DirectionalValveParams Valve() {
  DirectionalValveParams v;
  v.rated_flow = 40.0 / 60000.0;
  v.metering_dp = 10e5;
  v.return_dp = 10e5;
  v.deadband_out = 0.0;
  v.deadband_in = 0.0;
  v.spool_omega = 50.0;
  v.spool_zeta = 0.8;
  return v;
}
inline CounterbalanceParams Cbv() {
  CounterbalanceParams c;
  c.crack_pressure = 250e5;
  c.pilot_ratio = 8.0;
  c.rated_flow = 70.0 / 60000.0;
  c.rated_dp = 15e5;
  c.opening_band = 30e5;
  return c;
}
inline CylinderCircuitParams Circuit() {
  CylinderCircuitParams c;
  c.fluid = Oil();
  c.supply = Supply();
  c.valve = Valve();
  c.counterbalance = Cbv();
  c.cylinder.coulomb_velocity = 5e-3;
  return c;
}

// The crane's main circuit (mjcf/crane.xml) and its telescope circuit.
inline CylinderCircuitParams MainCircuit() {
  CylinderCircuitParams c = Circuit();
  c.valve.rated_flow = 6.66667e-4;
  c.valve.deadband_out = 0.24;
  c.valve.deadband_in = -0.22;
  c.counterbalance.crack_pressure = 250e5;
  c.counterbalance.pilot_ratio = 8.0;
  c.cylinder.bore = 0.16;
  c.cylinder.rod = 0.10;
  c.cylinder.stroke = 0.7;
  c.cylinder.dead_volume_a = c.cylinder.dead_volume_b = 0.5e-3;
  c.cylinder.coulomb = 2000.0;
  c.cylinder.viscous = 5000.0;
  return c;
}

inline TelescopeCircuitParams TelescopeCircuit() {
  TelescopeCircuitParams c;
  c.fluid = Oil();
  c.supply = Supply();
  c.valve = Valve();
  c.counterbalance = Cbv();
  c.recirculation_flow = 70.0 / 60000.0;
  c.recirculation_dp = 10e5;
  c.valve.rated_flow = 6.66667e-4;
  c.valve.return_dp = 26.4e5;
  c.valve.deadband_out = 0.33;
  c.valve.deadband_in = -0.33;
  c.counterbalance.crack_pressure = 200e5;
  c.counterbalance.pilot_ratio = 4.0;
  c.counterbalance.rated_flow = 1.166667e-3;
  const double rod[4] = {0.055, 0.055, 0.050, 0.050}, stroke[4] = {1.885, 1.950, 2.000, 2.100};
  for (int i = 0; i < 4; ++i) {
    c.cylinders[i].bore = 0.070;
    c.cylinders[i].rod = rod[i];
    c.cylinders[i].stroke = stroke[i];
    c.cylinders[i].viscous = 2000.0 + 100.0 * i;
  }
  c.line_volume_a = c.line_volume_b = 1.0e-3;
  return c;
}

}  // namespace crane::hydraulics::test
