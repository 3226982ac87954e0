// Flow laws and the smooth switching functions the valve models share.
#pragma once

#include <algorithm>
#include <cmath>

namespace crane::hydraulics {

// Turbulent orifice Q = k sqrt(|dp|) sign(dp), rounded into a laminar line
// below dp_t so that dQ/ddp stays finite at zero pressure drop:
//   Q = k dp / (dp^2 + dp_t^2)^(1/4)   [m^3/s], k [m^3/(s sqrt(Pa))], dp [Pa].
inline double OrificeFlow(double k, double dp, double dp_t) {
  return k * dp / std::sqrt(std::sqrt(dp * dp + dp_t * dp_t));
}

// dQ/ddp of OrificeFlow [m^3/(s Pa)]; k / sqrt(dp_t) at zero.
inline double OrificeFlowSlope(double k, double dp, double dp_t) {
  const double s = dp * dp + dp_t * dp_t;
  return k * (0.5 * dp * dp + dp_t * dp_t) / (s * std::sqrt(std::sqrt(s)));
}

// Flow of OrificeFlow and its partial derivatives: d_dp = dQ/ddp
// [m^3/(s Pa)] (OrificeFlowSlope) and d_k = dQ/dk = Q/k [sqrt(Pa)].
struct OrificeEval {
  double flow = 0.0, d_dp = 0.0, d_k = 0.0;
};
inline OrificeEval OrificeFlowAndSlopes(double k, double dp, double dp_t) {
  const double s = dp * dp + dp_t * dp_t;
  const double root = std::sqrt(std::sqrt(s));  // s^(1/4)
  return {k * dp / root, k * (0.5 * dp * dp + dp_t * dp_t) / (s * root), dp / root};
}

// Flow coefficient of an orifice that passes `flow` [m^3/s] at `dp` [Pa].
inline double FlowCoefficient(double flow, double dp) { return flow / std::sqrt(dp); }

// 0 below 0, 1 above 1, smoothstep (C1) between.
inline double SmoothStep(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// d SmoothStep / dt.
inline double SmoothStepSlope(double t) { return t <= 0.0 || t >= 1.0 ? 0.0 : 6.0 * t * (1.0 - t); }

// min(x, cap) with the corner rounded over +/- w (C1), for x, cap [any unit].
inline double SmoothMin(double x, double cap, double w) {
  const double d = x - cap;
  if (d <= -w) return x;
  if (d >= w) return cap;
  return x - (d + w) * (d + w) / (4.0 * w);
}

// d SmoothMin / dx.
inline double SmoothMinSlope(double x, double cap, double w) {
  const double d = x - cap;
  if (d <= -w) return 1.0;
  if (d >= w) return 0.0;
  return 1.0 - (d + w) / (2.0 * w);
}

// Two orifices in series act as one with 1/k^2 = 1/k1^2 + 1/k2^2 (turbulent law).
inline double SeriesCoefficient(double k1, double k2) {
  if (k1 <= 0.0 || k2 <= 0.0) return 0.0;
  return k1 * k2 / std::sqrt(k1 * k1 + k2 * k2);
}

// d SeriesCoefficient / dk1 = k2^3 / (k1^2 + k2^2)^(3/2) (1 at k1 = 0).
inline double SeriesCoefficientSlope(double k1, double k2) {
  if (k1 < 0.0 || k2 <= 0.0) return 0.0;
  const double s = k1 * k1 + k2 * k2;
  return k2 * k2 * k2 / (s * std::sqrt(s));
}

}  // namespace crane::hydraulics
