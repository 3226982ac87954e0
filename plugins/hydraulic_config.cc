#include "plugins/hydraulic_config.h"

#include <fmt/format.h>

namespace crane::plugins {

std::vector<const char*> SharedHydraulicAttributes() {
  return {"bulk_liquid",    "air_fraction", "supply_margin", "supply_max",     "rated_flow",  "metering_dp",
          "return_dp",      "deadband_out", "deadband_in",   "deadband_scale", "spool_omega", "spool_zeta",
          "crack_pressure", "pilot_ratio",  "cbv_flow",      "cbv_dp",         "cbv_band",    "substeps"};
}

hydraulics::Fluid ReadFluid(const Attributes& a) {
  hydraulics::Fluid f;
  f.bulk_liquid = a.Number("bulk_liquid", {1e7, 5e9, false, false, "Pa"});
  f.air_fraction = a.Number("air_fraction", {0.0, 0.5, false, false, ""});
  return f;
}

hydraulics::LoadSensingSupply ReadSupply(const Attributes& a) {
  hydraulics::LoadSensingSupply s;
  s.margin = a.Number("supply_margin", Positive("Pa", 1e8));
  s.max_pressure = a.Number("supply_max", Positive("Pa", 1e9));
  return s;
}

hydraulics::DirectionalValveParams ReadValve(const Attributes& a) {
  hydraulics::DirectionalValveParams v;
  v.rated_flow = a.Number("rated_flow", Positive("m^3/s", 1.0));
  v.metering_dp = a.Number("metering_dp", Positive("Pa", 1e8));
  v.return_dp = a.Number("return_dp", Positive("Pa", 1e8));
  v.deadband_out = a.Number("deadband_out", {0.0, 1.0, false, true, ""});
  v.deadband_in = a.Number("deadband_in", {-1.0, 0.0, true, false, ""});
  // A crane whose valves are not the datasheet's: both deadbands scaled (a
  // study's imperfection; the controller keeps inverting Table 6's). A scale
  // on the MJCF's numbers, not a plant number: absent, the identity.
  const double scale = a.Number("deadband_scale", NonNegative("", 2.5), 1.0);
  v.deadband_out *= scale;
  v.deadband_in *= scale;
  if (!(v.deadband_out < 1.0) || !(v.deadband_in > -1.0)) {
    a.Fail(fmt::format("'deadband_scale' = {} makes a deadband of {} or {}: outside (-1, 1)", scale, v.deadband_in,
                       v.deadband_out));
  }
  v.spool_omega = a.Number("spool_omega", Positive("rad/s", 1e4));
  v.spool_zeta = a.Number("spool_zeta", Positive("", 10.0));
  return v;
}

hydraulics::CounterbalanceParams ReadCounterbalance(const Attributes& a) {
  hydraulics::CounterbalanceParams c;
  c.crack_pressure = a.Number("crack_pressure", Positive("Pa", 1e9));
  c.pilot_ratio = a.Number("pilot_ratio", Positive("", 100.0));
  c.rated_flow = a.Number("cbv_flow", Positive("m^3/s", 1.0));
  c.rated_dp = a.Number("cbv_dp", Positive("Pa", 1e8));
  c.opening_band = a.Number("cbv_band", Positive("Pa", 1e8));
  return c;
}

int ReadSubsteps(const Attributes& a) { return a.Integer("substeps", 1, 1000); }

}  // namespace crane::plugins
