#include "hydraulics/fluid.h"

#include <algorithm>
#include <cmath>

namespace crane::hydraulics {

double Fluid::BulkModulus(double p) const {
  const double p_abs = std::max(p + p_atm, p_min + p_atm);
  // Air volume per unit of oil volume at p, relative to the value at p_atm.
  const double air = air_fraction / (1.0 - air_fraction) * std::pow(p_atm / p_abs, 1.0 / polytropic);
  const double e = air / (1.0 + air);
  return 1.0 / ((1.0 - e) / bulk_liquid + e / (polytropic * p_abs));
}

}  // namespace crane::hydraulics
