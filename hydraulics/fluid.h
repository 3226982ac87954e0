// Hydraulic oil with entrained air: the effective bulk modulus and its strong
// drop at low pressure, which sets the stiffness of the oil columns.
#pragma once

#include <limits>

namespace crane::hydraulics {

// A plant number not given: its value is the MJCF's (read by plugins/, which
// requires every one), never a fallback here. NaN, so a forgotten one shows.
inline constexpr double kFromMjcf = std::numeric_limits<double>::quiet_NaN();

// Pressures are gauge [Pa] everywhere in hydraulics/; p_atm converts to
// absolute where the gas law needs it.
struct Fluid {
  double bulk_liquid = kFromMjcf;   // liquid bulk modulus, pipes' and hoses' compliance included [Pa]
  double air_fraction = kFromMjcf;  // undissolved air by volume at atmospheric pressure [-]
  double polytropic = 1.4;      // air compressed faster than heat leaves it (adiabatic) [-]
  double p_atm = 1.01325e5;     // [Pa]
  double p_min = -0.95e5;       // floor of a chamber's gauge pressure (vapour pressure) [Pa]

  // Effective bulk modulus [Pa] of oil plus air at gauge pressure p [Pa]:
  // 1/beta = (1 - e)/beta_liquid + e/(n p_abs), with e the air's volume
  // fraction at p by the polytropic law.
  double BulkModulus(double p) const;
  // The same, and its derivative dbeta/dp [-] in *slope (zero on the floor p_min).
  double BulkModulus(double p, double* slope) const;
};

// Fluid::BulkModulus with its constants folded once, for the integrators'
// inner loops; the same arithmetic, so the same values bit for bit.
class BulkModulusLaw {
 public:
  explicit BulkModulusLaw(const Fluid& f);
  // beta(p) [Pa] and, if slope is not null, dbeta/dp [-].
  double operator()(double p, double* slope) const;

 private:
  double bulk_liquid_, inv_bulk_liquid_, polytropic_, inv_polytropic_, p_atm_, p_abs_min_, air_ratio_;
};

}  // namespace crane::hydraulics
