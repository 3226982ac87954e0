#include "controller/compensator/static_compensator.h"

namespace crane::controller {
namespace {

kinematics::LinkageTable TableOf(const kinematics::LinkageLayout& l, const kinematics::CylinderRange& r) {
  // A little past the strokes so that a modified reference near a stop stays tabulated.
  return kinematics::LinkageTable(l.lengths, r.reference_length + r.min_position - 0.02,
                                  r.reference_length + r.max_position + 0.02, 1024);
}

}  // namespace

StaticCompensator::StaticCompensator(const kinematics::CraneGeometry& g, const DeflectionEstimator& estimator,
                                     InverseActuator inverse)
    : g_(g), estimator_(&estimator), inverse_(inverse), main_table_(TableOf(g.main, g.main_range)),
      knuckle_table_(TableOf(g.knuckle, g.knuckle_range)) {}

double StaticCompensator::PinLength(const kinematics::LinkageTable& table, const std::array<double, 10>& poly,
                                    double angle) const {
  if (inverse_ == InverseActuator::kPolynomial) return kinematics::PinLengthPolynomial(poly, angle);
  double length = 0.0, slope = 0.0;
  table.Eval(angle, length, slope);
  return length;
}

StaticCompensator::Result StaticCompensator::Modify(const kinematics::CylinderPositions& ref, double scale) const {
  Result out{ref, Eigen::Vector2d::Zero(), false};
  const auto q = kinematics::CylindersToJoints(g_, ref);
  if (!q) return out;
  const auto tip = kinematics::ForwardKinematics(g_.dh, q->theta_m, q->theta_k, q->x_t);
  out.delta = scale * estimator_->Estimate(Eigen::Vector3d(ref.x_m, ref.x_k, ref.x_t));
  const auto aim = kinematics::InverseKinematics(g_.dh, {tip.x - out.delta.x(), tip.z - out.delta.y()}, ref.x_t);
  if (!aim) return out;
  out.modified.x_m = PinLength(main_table_, g_.main_polynomial, aim->theta_m) - g_.main_range.reference_length;
  out.modified.x_k =
      PinLength(knuckle_table_, g_.knuckle_polynomial, aim->theta_k) - g_.knuckle_range.reference_length;
  out.modified.x_t = ref.x_t;
  out.ok = true;
  return out;
}

}  // namespace crane::controller
