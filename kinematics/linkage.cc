#include "kinematics/linkage.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace crane::kinematics {
namespace {

// Angle opposite side c in a triangle with sides a, b, c; empty if it cannot close.
std::optional<double> LawOfCosines(double a, double b, double c) {
  const double v = (a * a + b * b - c * c) / (2.0 * a * b);
  if (!(v >= -1.0 && v <= 1.0)) return std::nullopt;
  return std::acos(v);
}

double Wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double angle) {
  return Eigen::Rotation2Dd(angle) * v;
}

double Direction(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

}  // namespace

std::optional<double> JointAngle(const LinkageLengths& l, double x) {
  const auto theta_a = LawOfCosines(l.la, l.lc, l.lb);  // eq. 22
  const auto theta_b = LawOfCosines(l.la, l.ld, x);     // eq. 23
  if (!theta_a || !theta_b || !(x > 0.0)) return std::nullopt;
  const double theta_c = *theta_a - *theta_b;  // eq. 24
  const double le = std::sqrt(l.lc * l.lc + l.ld * l.ld - 2.0 * l.lc * l.ld * std::cos(theta_c));  // eq. 25
  const auto theta_d = LawOfCosines(le, l.lg, l.lf);  // eq. 26
  const auto theta_e = LawOfCosines(l.lb, le, x);     // eq. 27
  if (!theta_d || !theta_e) return std::nullopt;
  return *theta_d + *theta_e - l.offset;  // eq. 28
}

std::optional<double> JointAngleSlope(const LinkageLengths& l, double x) {
  // Central difference of the closed form: accurate to ~1e-9 rad/m, which is
  // all Newton and the Jacobians need.
  const double h = 1e-6;
  const auto a = JointAngle(l, x - h), b = JointAngle(l, x + h);
  if (!a || !b) return std::nullopt;
  return (*b - *a) / (2.0 * h);
}

std::optional<double> PinLengthExact(const LinkageLengths& l, double angle, double lo, double hi) {
  auto f_lo = JointAngle(l, lo), f_hi = JointAngle(l, hi);
  if (!f_lo || !f_hi || angle < *f_lo - 1e-12 || angle > *f_hi + 1e-12) return std::nullopt;
  // Safeguarded Newton: keep a bracket, take Newton steps that stay inside it.
  double x = lo + (hi - lo) * (angle - *f_lo) / (*f_hi - *f_lo);
  for (int i = 0; i < 100; ++i) {
    const auto f = JointAngle(l, x);
    if (!f) return std::nullopt;
    const double r = *f - angle;
    if (std::abs(r) < 1e-13) return x;
    if (r > 0) hi = x; else lo = x;
    const auto s = JointAngleSlope(l, x);
    double next = (s && *s > 0) ? x - r / *s : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
    if (hi - lo < 1e-15) return x;
  }
  return x;
}

double PinLengthPolynomial(const std::array<double, 10>& p, double angle) {
  double x = 0.0;
  for (double c : p) x = x * angle + c;  // Horner, p9 first
  return x;
}

std::optional<LinkagePose> Assemble(const LinkageLayout& layout, double x) {
  const LinkageLengths& l = layout.lengths;
  LinkagePose pose;
  pose.Q = layout.joint;
  pose.P = pose.Q + l.lb * Eigen::Vector2d(std::cos(layout.base_direction), std::sin(layout.base_direction));
  const auto theta_p = LawOfCosines(l.la, l.lb, l.lc);  // angle at P between PQ and PO
  const auto theta_b = LawOfCosines(l.la, l.ld, x);
  if (!theta_p || !theta_b) return std::nullopt;
  pose.O = pose.P + l.la * Rotate((pose.Q - pose.P).normalized(), *theta_p);
  const Eigen::Vector2d op = pose.P - pose.O, oq = pose.Q - pose.O;
  const double sense = (op.x() * oq.y() - op.y() * oq.x()) > 0 ? 1.0 : -1.0;
  pose.R = pose.O + l.ld * Rotate(op.normalized(), sense * *theta_b);
  const Eigen::Vector2d qr = pose.R - pose.Q;
  const auto theta_d = LawOfCosines(qr.norm(), l.lg, l.lf);
  if (!theta_d) return std::nullopt;
  pose.S = pose.Q + l.lg * Rotate(qr.normalized(), *theta_d);
  double sweep = Direction(pose.S - pose.Q) - layout.base_direction;  // QP to QS, counter-clockwise
  sweep = std::fmod(sweep + 4.0 * std::numbers::pi, 2.0 * std::numbers::pi);
  pose.joint_angle = Wrap(sweep - l.offset);
  return pose;
}

double CouplerPinDirection(const LinkageLayout& layout) {
  return Wrap(layout.base_direction + layout.lengths.offset);
}

}  // namespace crane::kinematics
