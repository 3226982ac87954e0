#include "hydraulics/circuit.h"

#include <algorithm>
#include <cmath>

#include "hydraulics/orifice.h"

namespace crane::hydraulics {
namespace {

// dp/dt = beta(p) / V (Q(p) - D) for both chambers, and its Jacobian:
// beta / V dQ/dp from the valves plus beta'(p) / V (Q - D) on the diagonal.
PressureRates Rates(const BulkModulusLaw& beta, double volume_a, double volume_b, double displaced_a,
                    double displaced_b, double p_a, double p_b, const Flows& q, const FlowJacobian& dq) {
  double dba = 0.0, dbb = 0.0;
  const double ga = beta(p_a, &dba) / volume_a;
  const double gb = beta(p_b, &dbb) / volume_b;
  PressureRates r;
  r.a = ga * (q.a - displaced_a);
  r.b = gb * (q.b - displaced_b);
  r.a_a = ga * dq.a_a + dba / volume_a * (q.a - displaced_a);
  r.a_b = ga * dq.a_b;
  r.b_a = gb * dq.b_a;
  r.b_b = gb * dq.b_b + dbb / volume_b * (q.b - displaced_b);
  return r;
}

// Linearly implicit (Rosenbrock-Euler) sub-steps of the two chamber
// pressures, (I - h J) dp = h f with the analytic Jacobian J of Rates:
// stable for the stiff orifice and counterbalance terms at any step, exact
// in the limit of small steps.
//
// The sub-steps resolve the valves' stiff flows. With the ports blocked by
// the spool's overlap there are none: each chamber follows the piston alone,
// dp/dt = g(p) = -beta(p) / V dV/dt, and one step of dt differs from n
// sub-steps by (1/2 - 1/(2n)) dt^2 g g' (the methods' leading error terms).
// When that estimate is within blocked_tolerance [Pa] for both chambers the
// step is taken whole; otherwise the n sub-steps, the first reusing the rates
// already evaluated.
template <class RatesFn>
void PressureSubsteps(const Fluid& fluid, CircuitState& x, double dt, int substeps, bool blocked,
                      double blocked_tolerance, RatesFn&& rates) {
  int n = std::max(1, substeps);
  PressureRates r = rates(x.p_a, x.p_b);
  if (blocked && n > 1 && blocked_tolerance > 0.0) {
    const double k = 0.5 - 0.5 / n;
    if (k * std::abs(dt * r.a * dt * r.a_a) <= blocked_tolerance &&
        k * std::abs(dt * r.b * dt * r.b_b) <= blocked_tolerance) {
      n = 1;
    }
  }
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    if (i > 0) r = rates(x.p_a, x.p_b);
    const double m11 = 1.0 - h * r.a_a, m12 = -h * r.a_b, m21 = -h * r.b_a, m22 = 1.0 - h * r.b_b;
    const double det = m11 * m22 - m12 * m21;
    const double dpa = h * (m22 * r.a - m12 * r.b) / det;
    const double dpb = h * (m11 * r.b - m21 * r.a) / det;
    x.p_a = std::max(x.p_a + dpa, fluid.p_min);
    x.p_b = std::max(x.p_b + dpb, fluid.p_min);
  }
}

// Outflow from the a-side through the counterbalance valve and the
// directional valve's meter-out edge to tank [m^3/s], opening >= 0, and its
// derivatives with respect to p_a and p_b (the pilot).
double CounterbalancedOutflow(const CounterbalanceParams& cbv, const DirectionalValveParams& valve, double opening,
                              double p_a, double p_b, double p_tank, double& d_a, double& d_b) {
  double o_a = 0.0, o_b = 0.0;
  const double k1 = CounterbalanceCoefficient(cbv, CounterbalanceOpening(cbv, p_a, p_b, o_a, o_b));
  const double k2 = MeterOutCoefficient(valve, opening);
  const double k = SeriesCoefficient(k1, k2);
  const OrificeEval q = OrificeFlowAndSlopes(k, p_a - p_tank, valve.dp_transition);
  // dk/dp = dk/dk1 * dk1/dopening * dopening/dp; dk1/dopening = k1 / opening = the valve's rated coefficient.
  const double dk_dopening = SeriesCoefficientSlope(k1, k2) * CounterbalanceCoefficient(cbv, 1.0);
  d_a = q.d_dp + q.d_k * dk_dopening * o_a;
  d_b = q.d_k * dk_dopening * o_b;
  return q.flow;
}

// Both circuits' in-stroke at the opening o > 0: the pump meters into b; a
// returns to tank through the counterbalance valve that b's pressure pilots.
template <class Circuit>
Flows InStrokeFlows(const Circuit& c, double o, double p_a, double p_b, FlowJacobian& j) {
  double d_a = 0.0, d_b = 0.0;
  const Flows q{-CounterbalancedOutflow(c.counterbalance, c.valve, o, p_a, p_b, c.tank_pressure, d_a, d_b),
                MeterInFlow(c.valve, c.supply, o, p_b, &j.b_b)};
  j.a_a = -d_a;
  j.a_b = -d_b;
  return q;
}

// CylinderFlows at the metering edges' opening o = SpoolOpening(spool).
Flows CylinderFlowsAt(const CylinderCircuitParams& c, double o, double p_a, double p_b, FlowJacobian* jac) {
  FlowJacobian j;
  Flows q;
  if (o > 0.0) {
    // Out-stroke: pump to a through the counterbalance valve's check; b to tank.
    const OrificeEval out = OrificeFlowAndSlopes(MeterOutCoefficient(c.valve, o), p_b - c.tank_pressure,
                                                 c.valve.dp_transition);
    q = {MeterInFlow(c.valve, c.supply, o, p_a, &j.a_a), -out.flow};
    j.b_b = -out.d_dp;
  } else if (o < 0.0) {
    // In-stroke: pump to b; a to tank once the b-pressure pilots the counterbalance valve open.
    q = InStrokeFlows(c, -o, p_a, p_b, j);
  }
  // else: ports blocked by the spool's overlap, no flow
  if (jac != nullptr) *jac = j;
  return q;
}

// TelescopeFlows at the opening o.
Flows TelescopeFlowsAt(const TelescopeCircuitParams& c, double o, double p_a, double p_b, FlowJacobian* jac) {
  FlowJacobian j;
  Flows q;
  if (o > 0.0) {
    // Out-stroke (Figure 20a): pump to the a-line; the recirculating valve
    // returns the b-side oil into the a-line through its check valve, so the
    // net flow needed is the rods' area times the velocity.
    const double k_rec = FlowCoefficient(c.recirculation_flow, c.recirculation_dp) * SmoothStep(o / 0.05);
    const double dp_rec = p_b - p_a;
    const OrificeEval rec = OrificeFlowAndSlopes(k_rec, std::max(dp_rec, 0.0), c.valve.dp_transition);
    const double s_rec = dp_rec > 0.0 ? rec.d_dp : 0.0;  // the check valve closes below zero drop
    double d_in = 0.0;
    q = {MeterInFlow(c.valve, c.supply, o, p_a, &d_in) + rec.flow, -rec.flow};
    j = {d_in - s_rec, s_rec, s_rec, -s_rec};
  } else if (o < 0.0) {
    // In-stroke (Figure 20b): pump to the b-line; the a-side returns through
    // the counterbalance valve, piloted by the b-line.
    q = InStrokeFlows(c, -o, p_a, p_b, j);
  }
  if (jac != nullptr) *jac = j;
  return q;
}

}  // namespace

Flows CylinderFlows(const CylinderCircuitParams& c, double spool, double p_a, double p_b, FlowJacobian* jac) {
  return CylinderFlowsAt(c, SpoolOpening(c.valve, spool), p_a, p_b, jac);
}

void StepCylinder(const CylinderCircuitParams& c, CircuitState& x, double u, double s, double v, double dt) {
  SpoolStep(c.valve, u, dt, x.spool, x.spool_rate);
  const auto& cyl = c.cylinder;
  // Constant over the sub-steps: the opening, the volumes and displacements, the fluid law's constants.
  const double o = SpoolOpening(c.valve, x.spool);
  const double va = cyl.VolumeA(s), vb = cyl.VolumeB(s), da = cyl.AreaA() * v, db = -cyl.AreaB() * v;
  const BulkModulusLaw beta(c.fluid);
  PressureSubsteps(c.fluid, x, dt, c.substeps, o == 0.0, c.blocked_tolerance, [&](double pa, double pb) {
    FlowJacobian dq;
    const Flows q = CylinderFlowsAt(c, o, pa, pb, &dq);
    return Rates(beta, va, vb, da, db, pa, pb, q, dq);
  });
}

PressureRates CylinderPressureRates(const CylinderCircuitParams& c, double spool, double p_a, double p_b, double s,
                                    double v) {
  const auto& cyl = c.cylinder;
  FlowJacobian dq;
  const Flows q = CylinderFlows(c, spool, p_a, p_b, &dq);
  return Rates(BulkModulusLaw(c.fluid), cyl.VolumeA(s), cyl.VolumeB(s), cyl.AreaA() * v, -cyl.AreaB() * v, p_a, p_b,
               q, dq);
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

Flows TelescopeFlows(const TelescopeCircuitParams& c, double spool, double p_a, double p_b, FlowJacobian* jac) {
  return TelescopeFlowsAt(c, SpoolOpening(c.valve, spool), p_a, p_b, jac);
}

double TelescopeVolumeA(const TelescopeCircuitParams& c, const std::array<double, 4>& s) {
  double v = c.line_volume_a;
  for (int i = 0; i < 4; ++i) v += c.cylinders[i].VolumeA(s[i]);
  return v;
}

double TelescopeVolumeB(const TelescopeCircuitParams& c, const std::array<double, 4>& s) {
  double v = c.line_volume_b;
  for (int i = 0; i < 4; ++i) v += c.cylinders[i].VolumeB(s[i]);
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
  const double o = SpoolOpening(c.valve, x.spool);
  const double va = TelescopeVolumeA(c, s), vb = TelescopeVolumeB(c, s);
  const BulkModulusLaw beta(c.fluid);
  PressureSubsteps(c.fluid, x, dt, c.substeps, o == 0.0, c.blocked_tolerance, [&](double pa, double pb) {
    FlowJacobian dq;
    const Flows q = TelescopeFlowsAt(c, o, pa, pb, &dq);
    return Rates(beta, va, vb, displaced_a, displaced_b, pa, pb, q, dq);
  });
}

PressureRates TelescopePressureRates(const TelescopeCircuitParams& c, double spool, double p_a, double p_b,
                                     const std::array<double, 4>& s, const std::array<double, 4>& v) {
  double displaced_a = 0.0, displaced_b = 0.0;
  for (int i = 0; i < 4; ++i) {
    displaced_a += c.cylinders[i].AreaA() * v[i];
    displaced_b -= c.cylinders[i].AreaB() * v[i];
  }
  FlowJacobian dq;
  const Flows q = TelescopeFlows(c, spool, p_a, p_b, &dq);
  return Rates(BulkModulusLaw(c.fluid), TelescopeVolumeA(c, s), TelescopeVolumeB(c, s), displaced_a, displaced_b, p_a,
               p_b, q, dq);
}

double TelescopeForce(const TelescopeCircuitParams& c, const CircuitState& x, int i, double v) {
  const auto& cyl = c.cylinders[i];
  return x.p_a * cyl.AreaA() - x.p_b * cyl.AreaB() - cyl.Friction(v);
}

CircuitState TelescopeRestState(const TelescopeCircuitParams& c, int stage, double force, double p_b) {
  CircuitState x;
  x.p_b = p_b;
  x.p_a = (force + p_b * c.cylinders[stage].AreaB()) / c.cylinders[stage].AreaA();
  return x;
}

}  // namespace crane::hydraulics
