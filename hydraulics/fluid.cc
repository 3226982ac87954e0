#include "hydraulics/fluid.h"

#include <algorithm>
#include <cmath>

namespace crane::hydraulics {

double Fluid::BulkModulus(double p) const { return BulkModulusLaw(*this)(p, nullptr); }

double Fluid::BulkModulus(double p, double* slope) const { return BulkModulusLaw(*this)(p, slope); }

BulkModulusLaw::BulkModulusLaw(const Fluid& f)
    : bulk_liquid_(f.bulk_liquid),
      inv_bulk_liquid_(1.0 / f.bulk_liquid),
      polytropic_(f.polytropic),
      inv_polytropic_(1.0 / f.polytropic),
      p_atm_(f.p_atm),
      p_abs_min_(f.p_min + f.p_atm),
      air_ratio_(f.air_fraction / (1.0 - f.air_fraction)) {}

double BulkModulusLaw::operator()(double p, double* slope) const {
  const double p_abs = std::max(p + p_atm_, p_abs_min_);
  // Air volume per unit of oil volume at p, relative to the value at p_atm.
  const double air = air_ratio_ * std::pow(p_atm_ / p_abs, inv_polytropic_);
  const double e = air / (1.0 + air);
  const double n_p = polytropic_ * p_abs;
  const double beta = 1.0 / ((1.0 - e) / bulk_liquid_ + e / n_p);
  if (slope != nullptr) {
    if (p + p_atm_ < p_abs_min_) {
      *slope = 0.0;  // on the vapour floor
    } else {
      // d(air)/dp = -air / (n p_abs); de/dp = d(air)/dp / (1 + air)^2;
      // dbeta/dp = -beta^2 d(1/beta)/dp, 1/beta = (1 - e)/beta_l + e/(n p_abs).
      const double inv_n_p = 1.0 / n_p;
      const double one_air = 1.0 / (1.0 + air);
      const double de = -air * inv_n_p * one_air * one_air;
      const double dc = de * (inv_n_p - inv_bulk_liquid_) - e * inv_n_p / p_abs;
      *slope = -beta * beta * dc;
    }
  }
  return beta;
}

}  // namespace crane::hydraulics
