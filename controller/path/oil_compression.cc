#include "controller/path/oil_compression.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "controller/kinematics/nominal.h"
#include "controller/paper_parameters.h"
#include "controller/path/trajectory.h"

namespace crane::controller {
namespace {

constexpr double Area(double d) { return std::numbers::pi / 4.0 * d * d; }

}  // namespace

const std::array<OilColumn, 2> kNominalOilColumns{{
    {Area(kMainBore), Area(kMainBore) - Area(kMainRod), 0.5e-3, 0.5e-3, kMainCylinder.min_position,
     kMainCylinder.max_position},
    {Area(kKnuckleBore), Area(kKnuckleBore) - Area(kKnuckleRod), 0.5e-3, 0.5e-3, kKnuckleCylinder.min_position,
     kKnuckleCylinder.max_position},
}};

OilCompression::OilCompression(double period, const OilCompressionConfig& c)
    : period_(period), c_(c), stages_([&] {
        const Stages s{LowPass(period, c.filter_s), LowPass(period, c.filter_s)};
        return std::array<std::array<Stages, 2>, 2>{{{s, s}, {s, s}}};
      }()) {}

void OilCompression::Reset() {
  for (auto& cylinder : stages_) {
    for (auto& side : cylinder) {
      side.first.Reset();
      side.second.Reset();
    }
  }
}

std::array<double, 2> OilCompression::Step(const std::array<double, 3>& position, const std::array<double, 3>& p_a,
                                           const std::array<double, 3>& p_b, const std::array<double, 3>& velocity) {
  std::array<double, 2> v{};
  for (int i = 0; i < 2; ++i) {
    const std::array<double, 2> p{p_a[i], p_b[i]};
    std::array<double, 2> rate{};
    for (int side = 0; side < 2; ++side) {
      Stages& f = stages_[i][side];
      const double first = f.first.Step(p[side]);
      const double before = f.second.primed() ? f.second.value() : first;  // from rest: no step
      rate[side] = (f.second.Step(first) - before) / period_;
    }
    const OilColumn& o = kNominalOilColumns[i];
    const double s = std::clamp(position[i] - o.min_position, 0.0, o.max_position - o.min_position);
    if (velocity[i] >= kMovingReference) {  // metered into a: its oil expands as p_a falls
      v[i] = -(o.dead_a + o.area_a * s) / (c_.bulk_modulus * o.area_a) * rate[0];
    } else if (velocity[i] <= -kMovingReference) {  // metered into b
      const double stroke = o.max_position - o.min_position;
      v[i] = (o.dead_b + o.area_b * (stroke - s)) / (c_.bulk_modulus * o.area_b) * rate[1];
    }
  }
  return v;
}

}  // namespace crane::controller
