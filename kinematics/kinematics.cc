#include "kinematics/kinematics.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace crane::kinematics {
double CraneGeometry::TelescopeMax() const {
  double x = telescope_retracted;
  for (double h : telescope_strokes) x += h;
  return x;
}

TipPosition ForwardKinematics(const DhLengths& d, double tm, double tk, double xt) {
  const double cm = std::cos(tm), sm = std::sin(tm), cmk = std::cos(tm + tk), smk = std::sin(tm + tk);
  return {-d.l1 + d.l3 * cm - d.l4 * sm + d.l5 * cmk + d.l6 * smk + xt * cmk,   // eq. 3
          d.l2 + d.l3 * sm + d.l4 * cm + d.l5 * smk - d.l6 * cmk + xt * smk};   // eq. 4
}

std::optional<JointState> InverseKinematics(const DhLengths& d, TipPosition tip, double xt) {
  const double r2 = std::pow(tip.x + d.l1, 2) + std::pow(tip.z - d.l2, 2);  // eq. 5
  const double A = 2.0 * (d.l3 * d.l5 - d.l4 * d.l6 + d.l3 * xt);          // eq. 8
  const double B = 2.0 * (d.l3 * d.l6 + d.l4 * d.l5 + d.l4 * xt);          // eq. 9
  const double C = d.l3 * d.l3 + d.l4 * d.l4 + d.l5 * d.l5 + d.l6 * d.l6 + 2.0 * d.l5 * xt + xt * xt;  // eq. 10
  const double disc = A * A + B * B - C * C + 2.0 * C * r2 - r2 * r2;
  if (disc < 0.0) return std::nullopt;
  const double den = A - C + r2;
  const double root = std::sqrt(disc);
  // Eq. 11-12 with atan2 so that den -> 0 stays finite: both roots, take the smaller.
  const double t1 = 2.0 * std::atan2(B + root, den), t2 = 2.0 * std::atan2(B - root, den);
  auto wrap = [](double a) { return std::remainder(a, 2.0 * std::numbers::pi); };
  const double tk = std::min(wrap(t1), wrap(t2));
  const double D = d.l5 * std::sin(tk) - d.l6 * std::cos(tk) + xt * std::sin(tk) + d.l4;  // eq. 17
  const double E = d.l5 * std::cos(tk) + d.l6 * std::sin(tk) + xt * std::cos(tk) + d.l3;  // eq. 18
  const double n = D * D + E * E;
  const double c = (D * tip.z - D * d.l2 + E * tip.x + E * d.l1) / n;  // eq. 19
  const double s = (E * tip.z - E * d.l2 - D * tip.x - D * d.l1) / n;  // eq. 20
  return JointState{std::atan2(s, c), tk, xt};                          // eq. 21
}

std::string CheckStroke(const CraneGeometry& g, const CylinderPositions& x) {
  auto check = [](const char* name, const char* what, double v, double lo, double hi) -> std::string {
    if (std::isfinite(v) && v >= lo && v <= hi) return {};
    return fmt::format("{} = {} m is outside the {} stroke [{:.3f}, {:.3f}] m", name, v, what, lo, hi);
  };
  if (auto e = check("x_m", "main cylinder's", x.x_m, g.main_range.min_position, g.main_range.max_position); !e.empty())
    return e;
  if (auto e = check("x_k", "knuckle cylinder's", x.x_k, g.knuckle_range.min_position, g.knuckle_range.max_position);
      !e.empty())
    return e;
  return check("x_t", "telescope's", x.x_t, g.telescope_retracted, g.TelescopeMax());
}

double MainPinLength(const CraneGeometry& g, double x_m) { return x_m + g.main_range.reference_length; }
double KnucklePinLength(const CraneGeometry& g, double x_k) { return x_k + g.knuckle_range.reference_length; }

std::optional<JointState> CylindersToJoints(const CraneGeometry& g, const CylinderPositions& x) {
  const auto tm = JointAngle(g.main.lengths, MainPinLength(g, x.x_m));
  const auto tk = JointAngle(g.knuckle.lengths, KnucklePinLength(g, x.x_k));
  if (!tm || !tk) return std::nullopt;
  return JointState{*tm, *tk, x.x_t};
}

std::optional<CylinderPositions> JointsToCylinders(const CraneGeometry& g, const JointState& q,
                                                   InverseMethod method) {
  double lm, lk;
  if (method == InverseMethod::kPolynomial) {
    lm = PinLengthPolynomial(g.main_polynomial, q.theta_m);
    lk = PinLengthPolynomial(g.knuckle_polynomial, q.theta_k);
  } else {
    // Search a little past the end stops so the end points themselves invert.
    const double margin = 0.02;
    const auto m = PinLengthExact(g.main.lengths, q.theta_m,
                                  MainPinLength(g, g.main_range.min_position - margin),
                                  MainPinLength(g, g.main_range.max_position + margin));
    const auto k = PinLengthExact(g.knuckle.lengths, q.theta_k,
                                  KnucklePinLength(g, g.knuckle_range.min_position - margin),
                                  KnucklePinLength(g, g.knuckle_range.max_position + margin));
    if (!m || !k) return std::nullopt;
    lm = *m;
    lk = *k;
  }
  return CylinderPositions{lm - g.main_range.reference_length, lk - g.knuckle_range.reference_length, q.x_t};
}

std::array<double, 4> TelescopeSequence(const CraneGeometry& g, double x_t) {
  std::array<double, 4> s{};
  double rest = x_t - g.telescope_retracted;
  for (std::size_t i = 0; i < s.size(); ++i) {
    s[i] = std::clamp(rest, 0.0, g.telescope_strokes[i]);
    rest -= s[i];
  }
  return s;
}

std::optional<TipPosition> TipOf(const CraneGeometry& g, const CylinderPositions& x) {
  const auto q = CylindersToJoints(g, x);
  if (!q) return std::nullopt;
  return ForwardKinematics(g.dh, q->theta_m, q->theta_k, q->x_t);
}

double PolynomialInverseMaxError(const CraneGeometry& g, int samples) {
  double worst = 0.0;
  auto scan = [&](const LinkageLengths& l, const std::array<double, 10>& p, const CylinderRange& r) {
    for (int i = 0; i < samples; ++i) {
      const double pin = r.reference_length + r.min_position +
                         (r.max_position - r.min_position) * i / std::max(1, samples - 1);
      // The exact inverse at the angle eq. 28 gives is the pin length itself.
      const auto angle = JointAngle(l, pin);
      worst = std::max(worst, angle ? std::abs(PinLengthPolynomial(p, *angle) - pin) : INFINITY);
    }
  };
  scan(g.main.lengths, g.main_polynomial, g.main_range);
  scan(g.knuckle.lengths, g.knuckle_polynomial, g.knuckle_range);
  return worst;
}

}  // namespace crane::kinematics
