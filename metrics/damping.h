// The damping of a decaying oscillation, measured by fitting the whole
// response rather than a few of its extrema: a least-squares fit of
//   y(t) = c0 + c1 (t - t0) + e^{-sigma (t - t0)} (a cos w (t - t0) + b sin w (t - t0))
// (one damped mode with offset and drift) to every sample after t0, with the
// frequency w free. The linear coefficients are projected out (variable
// projection, Golub & Pereyra 1973), so only (sigma, w) are searched: a grid
// over w and zeta, then Levenberg-Marquardt. zeta = sigma / sqrt(sigma^2 + w^2).
// Sound from under one visible cycle (heavy damping) to twenty (light); the
// result says when the signal cannot determine zeta instead of giving a number.
// No MuJoCo: the deploy runtime measures its runs with it too.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace crane::metrics {

struct DampingFitOptions {
  // Largest relative 1-sigma uncertainty of zeta (from the fit's covariance and
  // residual) that still counts as determined.
  double max_relative_uncertainty = 0.1;
  // Least share of the response's variance (about its offset and drift) the mode must explain.
  double min_explained = 0.8;
  // Damping ratios above this are not an oscillation the data can time.
  double max_zeta = 0.95;
};

struct DampingFit {
  double damping_ratio = NAN;   // zeta [-]; NaN when not determined (see `reason`)
  double omega_d = NAN;         // damped frequency found [rad/s]
  double sigma = NAN;           // decay rate [1/s]
  double amplitude = NAN;       // sqrt(a^2 + b^2) at t0, in y's unit
  double offset = NAN;          // c0, in y's unit
  double zeta_uncertainty = NAN;  // 1-sigma [-]
  double explained = NAN;       // share of the variance about offset and drift the mode explains [-]
  int samples = 0;
  std::string reason;           // why zeta is NaN ("" when determined)
  bool determined() const { return std::isfinite(damping_ratio); }
};

// Fits y(t) for t >= t0 (t ascending, the same length as y).
DampingFit FitDampedMode(const std::vector<double>& t, const std::vector<double>& y, double t0,
                         const DampingFitOptions& options = {});

}  // namespace crane::metrics
