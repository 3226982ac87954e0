#include "hydraulics/fluid.h"

#include <algorithm>
#include <cmath>

namespace crane::hydraulics {

double Fluid::BulkModulus(double p) const { return BulkModulus(p, nullptr); }

double Fluid::BulkModulus(double p, double* slope) const {
  const bool floored = p + p_atm < p_min + p_atm;
  const double p_abs = std::max(p + p_atm, p_min + p_atm);
  // Air volume per unit of oil volume at p, relative to the value at p_atm.
  const double air = air_fraction / (1.0 - air_fraction) * std::pow(p_atm / p_abs, 1.0 / polytropic);
  const double e = air / (1.0 + air);
  const double compliance = (1.0 - e) / bulk_liquid + e / (polytropic * p_abs);
  const double beta = 1.0 / compliance;
  if (slope != nullptr) {
    if (floored) {
      *slope = 0.0;
    } else {
      // d air/dp = -air / (n p_abs); de/dp = (d air/dp) / (1 + air)^2;
      // dbeta/dp = -beta^2 d(compliance)/dp.
      const double de = -air / (polytropic * p_abs) / ((1.0 + air) * (1.0 + air));
      const double dc = de * (1.0 / (polytropic * p_abs) - 1.0 / bulk_liquid) - e / (polytropic * p_abs * p_abs);
      *slope = -beta * beta * dc;
    }
  }
  return beta;
}

}  // namespace crane::hydraulics
