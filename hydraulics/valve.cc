#include "hydraulics/valve.h"

#include <algorithm>
#include <cmath>

#include "hydraulics/orifice.h"

namespace crane::hydraulics {

double LoadSensingSupply::Pressure(double p_load) const { return Pressure(p_load, nullptr); }

double LoadSensingSupply::Pressure(double p_load, double* slope) const {
  // The cut-off is approached over 2 bar so that the flow stays smooth.
  const double demand = std::max(p_load, 0.0) + margin;
  if (slope != nullptr) *slope = p_load > 0.0 ? SmoothMinSlope(demand, max_pressure, 2e5) : 0.0;
  return SmoothMin(demand, max_pressure, 2e5);
}

double SpoolOpening(const DirectionalValveParams& v, double spool) {
  spool = std::clamp(spool, -1.0, 1.0);
  if (spool > v.deadband_out) return (spool - v.deadband_out) / (1.0 - v.deadband_out);
  if (spool < v.deadband_in) return (spool - v.deadband_in) / (1.0 + v.deadband_in);
  return 0.0;
}

double MeterInFlow(const DirectionalValveParams& v, const LoadSensingSupply& s, double opening, double p_load,
                   double* slope) {
  if (slope != nullptr) *slope = 0.0;
  opening = std::clamp(std::abs(opening), 0.0, 1.0);
  if (opening <= 0.0) return 0.0;
  double supply_slope = 0.0;
  const double available = s.Pressure(p_load, slope != nullptr ? &supply_slope : nullptr) - p_load;
  // The compensator throttles whatever exceeds metering_dp (corner rounded
  // over 2 bar); below it the metering edge sees all that is left.
  const double w = std::min(2e5, 0.5 * v.metering_dp);
  const double dp = SmoothMin(available, v.metering_dp, w);
  if (dp <= 0.0) return 0.0;  // load-holding check valve
  const double k = FlowCoefficient(v.rated_flow, v.metering_dp);
  // Scaled so that exactly rated_flow passes at metering_dp despite the laminar rounding.
  const double scale = std::sqrt(v.metering_dp) / (v.metering_dp / std::sqrt(std::sqrt(
                           v.metering_dp * v.metering_dp + v.dp_transition * v.dp_transition)));
  if (slope != nullptr) {
    // d(available)/dp_load = supply_slope - 1, through the compensator's corner.
    const double corner = SmoothMinSlope(available, v.metering_dp, w);
    if (corner != 0.0) {
      *slope = opening * scale * OrificeFlowSlope(k, dp, v.dp_transition) * corner * (supply_slope - 1.0);
    }
  }
  return opening * scale * OrificeFlow(k, dp, v.dp_transition);
}

double MeterOutCoefficient(const DirectionalValveParams& v, double opening) {
  return std::clamp(std::abs(opening), 0.0, 1.0) * FlowCoefficient(v.rated_flow, v.return_dp);
}

void SpoolStep(const DirectionalValveParams& v, double u, double dt, double& spool, double& spool_rate) {
  // x'' = w^2 (u - x) - 2 z w x', sub-stepped semi-implicitly at w h <= 0.01
  // (damping ratio within 0.5% of z; 5 sub-steps at 50 rad/s and 1 ms).
  u = std::clamp(u, -1.0, 1.0);
  if (spool == u && spool_rate == 0.0) return;  // at rest at the command: the steps below would leave it there
  const double w = v.spool_omega, z = v.spool_zeta;
  const int n = std::max(1, static_cast<int>(std::ceil(dt * w / 0.01 - 1e-9)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    spool_rate = (spool_rate + h * w * w * (u - spool)) / (1.0 + 2.0 * z * w * h);
    spool += h * spool_rate;
  }
}

double CounterbalanceOpening(const CounterbalanceParams& c, double p_load, double p_pilot) {
  const double drive = p_load + c.pilot_ratio * std::max(p_pilot, 0.0) - c.crack_pressure;
  return SmoothStep(drive / c.opening_band);
}

double CounterbalanceOpening(const CounterbalanceParams& c, double p_load, double p_pilot, double& d_load,
                             double& d_pilot) {
  const double drive = p_load + c.pilot_ratio * std::max(p_pilot, 0.0) - c.crack_pressure;
  const double t = drive / c.opening_band;
  d_load = SmoothStepSlope(t) / c.opening_band;
  d_pilot = p_pilot > 0.0 ? c.pilot_ratio * d_load : 0.0;
  return SmoothStep(t);
}

double CounterbalanceCoefficient(const CounterbalanceParams& c, double opening) {
  return opening * FlowCoefficient(c.rated_flow, c.rated_dp);
}

}  // namespace crane::hydraulics
