// Beyond the paper: the cylinder velocity that the oil columns' compression adds to the valve's
// flow while the load pressure changes along a path. The valve meters oil into one chamber
// (a-side moving out, b-side moving in); as that chamber's pressure p changes, its oil of volume V
// changes volume by V / beta dp, so the piston moves by -V / (beta A) dp beyond the metered flow.
// On the lab and sim paths the main chamber's pressure falls by about 30 bar as the telescope
// retracts: 0.8 mm of main cylinder that the feedforward does not know of, which the proportional
// loop leaves as a lead of k_ff / k_p times that velocity (docs/controller.md, "During the motion").
// The controller's own nominal oil columns (kNominalOilColumns); the pressures are the measured
// ones, low-passed twice so that the first mode's ringing does not reach the valves.
#pragma once

#include <array>

#include "controller/filter/low_pass.h"

namespace crane::controller {

// One cylinder's oil columns as the controller assumes them.
struct OilColumn {
  double area_a;     // piston area [m^2]
  double area_b;     // annulus area [m^2]
  double dead_a;     // a-side volume at the retracted stop, hoses included [m^3]
  double dead_b;     // b-side volume at the extended stop [m^3]
  double min_position, max_position;  // the stroke in sensor coordinates [m]
};

// Main and knuckle: 160 / 100 mm and 150 / 100 mm bore / rod (docs/model.md, "Sizes from Table 7"), 0.5 l
// of dead volume a side, the strokes of controller/kinematics/nominal.h.
extern const std::array<OilColumn, 2> kNominalOilColumns;

struct OilCompressionConfig {
  bool enabled = true;           // beyond the paper (off in its preset): docs/controller.md "During the motion"
  double bulk_modulus = 1.6e9;   // the oil's, hoses included, as the controller assumes it [Pa]
  double filter_s = 0.5;         // time constant of each of the two low-pass stages on the pressures [s]
};

class OilCompression {
 public:
  OilCompression(double period, const OilCompressionConfig& c);
  void Reset();
  // The velocity [m/s] the oil adds to main's and knuckle's metered flow at `position` [m] with
  // chamber pressures p_a, p_b [Pa], moving as the reference's `velocity` says (none slower than
  // kMovingReference, controller/path/trajectory.h).
  std::array<double, 2> Step(const std::array<double, 3>& position, const std::array<double, 3>& p_a,
                             const std::array<double, 3>& p_b, const std::array<double, 3>& velocity);

 private:
  struct Stages {
    LowPass first, second;
  };
  double period_;
  OilCompressionConfig c_;
  std::array<std::array<Stages, 2>, 2> stages_;  // per cylinder and side (a, b)
};

}  // namespace crane::controller
