#include "hydraulics/circuit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hydraulics/orifice.h"

namespace crane::hydraulics {
namespace {

// One linearly implicit (Rosenbrock-Euler) step of the two chamber pressures
//   dp/dt = beta(p) / V * (Q(p) - dV/dt)
// with the flow Jacobian by finite differences: stable for the stiff orifice
// and counterbalance terms at any step, exact in the limit of small steps.
template <class FlowFn>
void PressureSubsteps(const Fluid& fluid, CircuitState& x, double volume_a, double volume_b, double displaced_a,
                      double displaced_b, double dt, int substeps, FlowFn&& flows) {
  const int n = std::max(1, substeps);
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    const Flows q = flows(x.p_a, x.p_b);
    const double ga = fluid.BulkModulus(x.p_a) / volume_a;
    const double gb = fluid.BulkModulus(x.p_b) / volume_b;
    const double fa = ga * (q.a - displaced_a);
    const double fb = gb * (q.b - displaced_b);
    // Jacobian of the flows; the step scales with the pressures' magnitude.
    const double da = 1e-4 * std::max(std::abs(x.p_a), 1e5);
    const double db = 1e-4 * std::max(std::abs(x.p_b), 1e5);
    const Flows qa = flows(x.p_a + da, x.p_b);
    const Flows qb = flows(x.p_a, x.p_b + db);
    const double j11 = ga * (qa.a - q.a) / da, j12 = ga * (qb.a - q.a) / db;
    const double j21 = gb * (qa.b - q.b) / da, j22 = gb * (qb.b - q.b) / db;
    // (I - h J) dp = h f
    const double m11 = 1.0 - h * j11, m12 = -h * j12, m21 = -h * j21, m22 = 1.0 - h * j22;
    const double det = m11 * m22 - m12 * m21;
    const double dpa = h * (m22 * fa - m12 * fb) / det;
    const double dpb = h * (m11 * fb - m21 * fa) / det;
    x.p_a = std::max(x.p_a + dpa, fluid.p_min);
    x.p_b = std::max(x.p_b + dpb, fluid.p_min);
  }
}

// Outflow from the a-side through the counterbalance valve and the
// directional valve's meter-out edge to tank [m^3/s], opening >= 0.
double CounterbalancedOutflow(const CounterbalanceParams& cbv, const DirectionalValveParams& valve, double opening,
                              double p_a, double p_b, double p_tank) {
  const double k = SeriesCoefficient(CounterbalanceCoefficient(cbv, CounterbalanceOpening(cbv, p_a, p_b)),
                                     MeterOutCoefficient(valve, opening));
  return OrificeFlow(k, p_a - p_tank, valve.dp_transition);
}

}  // namespace

Flows CylinderFlows(const CylinderCircuitParams& c, double spool, double p_a, double p_b) {
  const double o = SpoolOpening(c.valve, spool);
  if (o > 0.0) {
    // Out-stroke: pump to a through the counterbalance valve's check; b to tank.
    return {MeterInFlow(c.valve, c.supply, o, p_a),
            -OrificeFlow(MeterOutCoefficient(c.valve, o), p_b - c.tank_pressure, c.valve.dp_transition)};
  }
  if (o < 0.0) {
    // In-stroke: pump to b; a to tank once the b-pressure pilots the counterbalance valve open.
    return {-CounterbalancedOutflow(c.counterbalance, c.valve, -o, p_a, p_b, c.tank_pressure),
            MeterInFlow(c.valve, c.supply, -o, p_b)};
  }
  return {0.0, 0.0};  // ports blocked by the spool's overlap
}

void StepCylinder(const CylinderCircuitParams& c, CircuitState& x, double u, double s, double v, double dt) {
  SpoolStep(c.valve, u, dt, x.spool, x.spool_rate);
  const auto& cyl = c.cylinder;
  const double spool = x.spool;
  PressureSubsteps(c.fluid, x, cyl.VolumeA(s), cyl.VolumeB(s), cyl.AreaA() * v, -cyl.AreaB() * v, dt, c.substeps,
                   [&](double pa, double pb) { return CylinderFlows(c, spool, pa, pb); });
}

double CylinderForce(const CylinderCircuitParams& c, const CircuitState& x, double v) {
  return x.p_a * c.cylinder.AreaA() - x.p_b * c.cylinder.AreaB() - c.cylinder.Friction(v);
}

CircuitState CylinderRestState(const CylinderCircuitParams& c, double force, double p_b) {
  CircuitState x;
  x.p_b = p_b;
  x.p_a = (force + p_b * c.cylinder.AreaB()) / c.cylinder.AreaA();
  return x;
}

double TelescopicCylinder::AreaA() const { return std::numbers::pi / 4.0 * outer_tube_inner * outer_tube_inner; }
double TelescopicCylinder::AreaB() const {
  return std::numbers::pi / 4.0 * (outer_tube_inner * outer_tube_inner - middle_tube_outer * middle_tube_outer);
}

Flows TelescopeFlows(const TelescopeCircuitParams& c, double spool, double p_a, double p_b) {
  const double o = SpoolOpening(c.valve, spool);
  if (o > 0.0) {
    // Out-stroke (Figure 20a): pump to the a-line; the recirculating valve
    // returns the b-side oil into the a-line through its check valve, so the
    // net flow needed is the rods' area times the velocity.
    const double k_rec = FlowCoefficient(c.recirculation_flow, c.recirculation_dp) * SmoothStep(o / 0.05);
    const double q_rec = OrificeFlow(k_rec, std::max(p_b - p_a, 0.0), c.valve.dp_transition);
    return {MeterInFlow(c.valve, c.supply, o, p_a) + q_rec, -q_rec};
  }
  if (o < 0.0) {
    // In-stroke (Figure 20b): pump to the b-line; the a-side returns through
    // the counterbalance valve, piloted by the b-line.
    return {-CounterbalancedOutflow(c.counterbalance, c.valve, -o, p_a, p_b, c.tank_pressure),
            MeterInFlow(c.valve, c.supply, -o, p_b)};
  }
  return {0.0, 0.0};
}

double TelescopeVolumeA(const TelescopeCircuitParams& c, const std::array<double, 4>& s) {
  double v = c.line_volume_a;
  for (int i = 0; i < 4; ++i) v += c.cylinders[i].AreaA() * std::clamp(s[i], 0.0, c.cylinders[i].stroke);
  return v;
}

double TelescopeVolumeB(const TelescopeCircuitParams& c, const std::array<double, 4>& s) {
  double v = c.line_volume_b;
  for (int i = 0; i < 4; ++i) {
    const auto& cyl = c.cylinders[i];
    v += cyl.AreaB() * (cyl.stroke - std::clamp(s[i], 0.0, cyl.stroke));
  }
  return v;
}

void StepTelescope(const TelescopeCircuitParams& c, CircuitState& x, double u, const std::array<double, 4>& s,
                   const std::array<double, 4>& v, double dt) {
  SpoolStep(c.valve, u, dt, x.spool, x.spool_rate);
  double displaced_a = 0.0, displaced_b = 0.0;
  for (int i = 0; i < 4; ++i) {
    displaced_a += c.cylinders[i].AreaA() * v[i];
    displaced_b -= c.cylinders[i].AreaB() * v[i];
  }
  const double spool = x.spool;
  PressureSubsteps(c.fluid, x, TelescopeVolumeA(c, s), TelescopeVolumeB(c, s), displaced_a, displaced_b, dt,
                   c.substeps, [&](double pa, double pb) { return TelescopeFlows(c, spool, pa, pb); });
}

double TelescopeForce(const TelescopeCircuitParams& c, const CircuitState& x, int i, double v) {
  const auto& cyl = c.cylinders[i];
  return x.p_a * cyl.AreaA() - x.p_b * cyl.AreaB() - cyl.viscous * v;
}

CircuitState TelescopeRestState(const TelescopeCircuitParams& c, int stage, double force, double p_b) {
  CircuitState x;
  x.p_b = p_b;
  x.p_a = (force + p_b * c.cylinders[stage].AreaB()) / c.cylinders[stage].AreaA();
  return x;
}

}  // namespace crane::hydraulics
