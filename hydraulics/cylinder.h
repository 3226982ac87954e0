// A double-acting cylinder: areas, chamber volumes over the stroke, and
// friction that is smooth through zero velocity. The one cylinder type of
// hydraulics/: the main and knuckle circuits have one each, the telescope
// circuit four in parallel (Table 5).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hydraulics/fluid.h"  // kFromMjcf

namespace crane::hydraulics {

struct CylinderParams {
  double bore = 0.0;        // piston diameter [m] (telescope, Table 5: D_i,o, the outer tube's inner diameter)
  double rod = 0.0;         // rod diameter [m] (telescope: D_o,m, the middle tube's outer diameter)
  double stroke = 0.0;      // [m] (telescope: h)
  double dead_volume_a = 0.0;  // a-side (piston) volume at the retracted stop, hoses and valve ports included [m^3]
  double dead_volume_b = 0.0;  // b-side (annulus) volume at the extended stop, likewise [m^3]
  double coulomb = 0.0;     // Coulomb friction [N] (zero for the telescope: MuJoCo's joint frictionloss there)
  double viscous = 0.0;     // viscous friction [N s/m]
  double coulomb_velocity = kFromMjcf;  // velocity over which the Coulomb force builds up (tanh) [m/s]

  // Areas [m^2]: piston (a-side, eq. 63) and annulus (b-side, eq. 64).
  double AreaA() const { return std::numbers::pi / 4.0 * bore * bore; }
  double AreaB() const { return std::numbers::pi / 4.0 * (bore * bore - rod * rod); }
  // Chamber volumes [m^3] at piston position s [m] from the retracted stop;
  // past a stop the volume stays at the stop's (the stop is the mechanics').
  double VolumeA(double s) const { return dead_volume_a + AreaA() * std::clamp(s, 0.0, stroke); }
  double VolumeB(double s) const { return dead_volume_b + AreaB() * (stroke - std::clamp(s, 0.0, stroke)); }
  // Friction force opposing velocity v [m/s], [N].
  double Friction(double v) const {
    const double viscous_force = viscous * v;
    return coulomb == 0.0 ? viscous_force : coulomb * std::tanh(v / coulomb_velocity) + viscous_force;
  }
};

}  // namespace crane::hydraulics
