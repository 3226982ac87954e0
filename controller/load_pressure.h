// Eq. 52, the main cylinder's load pressure p_L = p_a - (A_b / A_a) p_b, in one
// function for the controller (the dynamic compensator's and the payload
// adaptation's input), the estimator's training samples and the stability
// analysis (its output row and its traces): one definition, one unit.
#pragma once

#include <Eigen/Core>

#include "controller/paper_parameters.h"

namespace crane::controller {

// [bar] from the chamber pressures [Pa].
inline double LoadPressureBar(double p_a, double p_b, double area_ratio = kMainAreaRatio) {
  return (p_a - area_ratio * p_b) * 1e-5;
}

// The same map on rows of a linearization (eq. 52 is linear): bar per state unit from Pa per state unit.
inline Eigen::RowVectorXd LoadPressureBar(const Eigen::RowVectorXd& p_a, const Eigen::RowVectorXd& p_b,
                                          double area_ratio = kMainAreaRatio) {
  return (p_a - area_ratio * p_b) * 1e-5;
}

}  // namespace crane::controller
