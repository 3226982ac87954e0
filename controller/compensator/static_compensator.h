// Static deflection compensator (Figure 14): the cylinder references go
// through actuator kinematics (eq. 22-28) and forward kinematics (eq. 3-4)
// to the Cartesian reference; the estimated deflection is removed from it
// (aim = reference - delta); inverse kinematics (eq. 5-21, x_t held) and
// inverse actuator kinematics give the modified main and knuckle references.
// The telescope reference is used but not modified.
#pragma once

#include <memory>

#include "controller/estimator/estimator.h"
#include "kinematics/kinematics.h"
#include "kinematics/linkage_table.h"

namespace crane::controller {

// How the modified joint angles become cylinder lengths: the paper's Table 4
// polynomials (eq. 29, within 0.42 mm), or a table of the exact inverse
// (within 1e-9 m, as fast), the default.
enum class InverseActuator { kTable, kPolynomial };

class StaticCompensator {
 public:
  // Setup allocates (the inverse tables); Modify does not.
  StaticCompensator(const kinematics::CraneGeometry& g, const DeflectionEstimator& estimator,
                    InverseActuator inverse = InverseActuator::kTable);

  struct Result {
    kinematics::CylinderPositions modified;  // [m]
    Eigen::Vector2d delta;                   // estimated deflection [m]
    bool ok;                                 // false: out of reach, modified = reference
  };
  // `scale` multiplies the estimated deflection (payload over the
  // estimator's payload; 1 for the paper's compensator).
  Result Modify(const kinematics::CylinderPositions& reference, double scale = 1.0) const;

 private:
  double PinLength(const kinematics::LinkageTable& table, const std::array<double, 10>& poly, double angle) const;

  kinematics::CraneGeometry g_;
  const DeflectionEstimator* estimator_;
  InverseActuator inverse_;
  kinematics::LinkageTable main_table_, knuckle_table_;
};

}  // namespace crane::controller
