// The valves of one crane function (Figure 2): a pressure-compensated
// proportional directional valve fed by a load-sensing pump, and the
// counterbalance valve on the cylinder's load-holding port.
#pragma once

#include "hydraulics/fluid.h"  // kFromMjcf

namespace crane::hydraulics {

// Load-sensing pump: supply pressure follows the highest load pressure plus
// a margin, up to the pressure cut-off. The pump's flow covers every section
// at full command (no flow saturation).
struct LoadSensingSupply {
  double margin = kFromMjcf;        // [Pa]
  double max_pressure = kFromMjcf;  // pressure cut-off [Pa]

  // Supply pressure [Pa] for a load pressure [Pa].
  double Pressure(double p_load) const;
  // The same, and d(supply)/d(p_load) [-] in *slope.
  double Pressure(double p_load, double* slope) const;
};

struct DirectionalValveParams {
  double rated_flow = kFromMjcf;    // metered flow at full opening [m^3/s]
  double metering_dp = kFromMjcf;   // pressure drop the compensator holds across the metering edge [Pa]
  double return_dp = kFromMjcf;     // drop across the meter-out edge (port to tank) at rated flow [Pa]
  double deadband_out = kFromMjcf;  // spool overlap in command units, out-stroke (Table 6 u+) [-]
  double deadband_in = kFromMjcf;   // in-stroke, negative (Table 6 u-) [-]
  double spool_omega = kFromMjcf;   // natural frequency of the spool's second-order response [rad/s]
  double spool_zeta = kFromMjcf;    // its damping ratio [-]
  double dp_transition = 0.5e5;  // laminar region of the orifices [Pa]
};

// Opening of the metering edges [-1, 1] for a spool position [-1, 1]: zero
// inside the overlap (the deadband eq. 66 inverts), linear beyond it.
double SpoolOpening(const DirectionalValveParams& v, double spool);

// Flow [m^3/s] from supply into the port being fed, load pressure p_load
// [Pa], at |opening| in [0, 1]. While the supply margin lasts, the
// compensator holds metering_dp and the flow is opening * rated_flow whatever
// the load; past it the flow falls with the square root of the remaining drop,
// and the load-holding check valve stops reverse flow.
// With slope, also dQ/dp_load [m^3/(s Pa)] in *slope (supply, compensator
// corner and metering orifice; zero while the compensator holds metering_dp).
double MeterInFlow(const DirectionalValveParams& v, const LoadSensingSupply& s, double opening, double p_load,
                   double* slope = nullptr);

// Flow coefficient [m^3/(s sqrt(Pa))] of the meter-out edge at |opening|.
double MeterOutCoefficient(const DirectionalValveParams& v, double opening);

// Spool second-order response to command u over dt [s] (exact for u held).
void SpoolStep(const DirectionalValveParams& v, double u, double dt, double& spool, double& spool_rate);

// Counterbalance valve: free flow into the cylinder through its check valve;
// out of it only when the load pressure plus pilot_ratio times the pilot
// pressure (the opposite line) exceeds the crack setting.
struct CounterbalanceParams {
  double crack_pressure = kFromMjcf;  // [Pa]
  double pilot_ratio = kFromMjcf;     // pilot area over seat area [-]
  double rated_flow = kFromMjcf;      // [m^3/s] at rated_dp, fully open
  double rated_dp = kFromMjcf;        // [Pa]
  double opening_band = kFromMjcf;    // rise of load + ratio * pilot above crack to open fully [Pa]
};

// Opening [0, 1] for load-side and pilot pressures [Pa].
double CounterbalanceOpening(const CounterbalanceParams& c, double p_load, double p_pilot);
// The same, and its derivatives [1/Pa] with respect to p_load and p_pilot.
double CounterbalanceOpening(const CounterbalanceParams& c, double p_load, double p_pilot, double& d_load,
                             double& d_pilot);

// Flow coefficient of the counterbalance valve at that opening.
double CounterbalanceCoefficient(const CounterbalanceParams& c, double opening);

}  // namespace crane::hydraulics
