// A small estimator network with hand-chosen weights and ranges, for the tests that compute its
// output by hand (tests/estimator_test.cc) and that need an estimator to drive (tests/controller_test.cc).
#pragma once

#include "controller/estimator/estimator.h"

namespace crane::controller::test {

inline Network SmallNetwork() {
  Network n;
  for (int j = 0; j < kHidden; ++j) {
    for (int k = 0; k < kInputs; ++k) n.w_h(j, k) = 0.1 * (j + 1) - 0.2 * k;
    n.b_h(j) = 0.05 * j - 0.2;
    n.w_y(0, j) = 0.3 - 0.05 * j;
    n.w_y(1, j) = -0.1 + 0.02 * j;
  }
  n.b_y << 0.1, -0.2;
  n.x_min << 0.3, 0.5, 2.0;
  n.x_max << 0.6, 0.7, 4.5;
  n.y_min << -0.06, -0.15;
  n.y_max << 0.07, -0.04;
  return n;
}

}  // namespace crane::controller::test
