#include "controller/kinematics/nominal.h"

#include <numbers>

namespace crane::controller {

const kinematics::CraneGeometry& NominalGeometry() {
  static const kinematics::CraneGeometry g = [] {
    constexpr double deg = std::numbers::pi / 180.0;
    kinematics::CraneGeometry c;
    c.dh = kTable1;
    // Main cylinder base pin 85 deg below the main joint's horizontal, on the
    // column; knuckle cylinder base under the main boom, 10 deg below its axis
    // looking back (docs/model.md, "Linkage placement").
    c.main = {kMainLinkage, {-c.dh.l1, c.dh.l2}, -85.0 * deg};
    c.knuckle = {kKnuckleLinkage, {c.dh.l3, c.dh.l4}, 190.0 * deg};
    c.main_polynomial = kMainPolynomial;
    c.knuckle_polynomial = kKnucklePolynomial;
    c.main_range = kMainCylinder;
    c.knuckle_range = kKnuckleCylinder;
    c.telescope_retracted = kTelescopeRetracted;
    c.telescope_strokes = kTelescopeStrokes;
    return c;
  }();
  return g;
}

}  // namespace crane::controller
