// A valve for the controller's tests without MuJoCo: the share of its opening past a deadband
// (Table 6's scaled), linear beyond it, as the plant's valve without its dynamics.
#pragma once

#include "controller/controller_config.h"
#include "controller/path/deadband.h"

namespace crane::controller::test {

// The opening [-1, 1] of a valve whose deadband is `scale` x `d` at command u.
inline double ValveOpening(const Deadband& d, double scale, double u) {
  const double out = d.out * scale, in = d.in * scale;
  return u > out ? (u - out) / (1 - out) : u < in ? (u - in) / (1 + in) : 0.0;
}

// Cylinder i's velocity [m/s] behind that valve at command u: Table 7's 1/k_ff each way times the
// opening.
inline double CylinderVelocity(const ControllerConfig& cfg, int i, double scale, double u) {
  const double open = ValveOpening(cfg.deadband[i], scale, u);
  return open / (open > 0 ? cfg.kff_out[i] : cfg.kff_in[i]);
}

}  // namespace crane::controller::test
