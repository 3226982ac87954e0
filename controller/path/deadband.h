// Eq. 66: deadband compensation of a valve command, with Table 6's deadbands.
#pragma once

#include <algorithm>

namespace crane::controller {

struct Deadband {
  double out = 0.0;            // u+ (> 0): out-stroke deadband [-]
  double in = 0.0;             // u- (< 0): in-stroke deadband [-]
  double transition = 0.01;    // u~: the region over which u-hat ramps up from 0 [-]
};

// Table 6, with eq. 66 as the paper uses it (transition 0.01).
inline constexpr Deadband kMainDeadband{0.24, -0.22, 0.01};
inline constexpr Deadband kKnuckleDeadband{0.20, -0.31, 0.01};
inline constexpr Deadband kTelescopeDeadband{0.33, -0.33, 0.01};

// The same deadband with another transition region.
constexpr Deadband WithTransition(Deadband d, double transition) {
  d.transition = transition;
  return d;
}

// The command at which the valve `d` describes begins to open in the direction of `sign` (> 0: out):
// through eq. 66, its transition u~ (eq. 66 maps u~ onto the deadband's edge); without it, the
// deadband itself.
inline double OpeningCommand(const Deadband& d, bool through_eq66, double sign) {
  return through_eq66 ? d.transition : (sign > 0 ? d.out : -d.in);
}

// u -> u-hat, eq. 66 (continuous; 0 at 0).
inline double CompensateDeadband(const Deadband& d, double u) {
  if (u > 0) return std::min(d.out + (1.0 - d.out) * u, d.out / d.transition * u);
  return std::max(d.in + (1.0 + d.in) * u, -d.in / d.transition * u);
}

}  // namespace crane::controller
