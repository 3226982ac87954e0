// The damping of a decaying oscillation, measured by fitting the whole
// response rather than a few of its extrema: a least-squares fit of
//   y(t) = c0 + c1 tau + sum_k e^{-sigma_k tau} (a_k cos w_k tau + b_k sin w_k tau),  tau = t - t0
// (one or two damped modes with offset and drift) to every sample after t0,
// with the frequencies w_k free. The linear coefficients are projected out
// (variable projection, Golub & Pereyra 1973), so only (sigma_k, w_k) are
// searched: a grid over w and zeta, then Levenberg-Marquardt with the exact
// Golub-Pereyra Jacobian. zeta = sigma / sqrt(sigma^2 + w^2).
// One mode is fitted first. A second is then sought beside it (the grid again,
// the first mode held, frequencies within 15% of its own left out), both are
// refined together, and the second is kept only when it pays for its six
// parameters (4 linear, 2 nonlinear) by the Bayesian information criterion
// (Schwarz 1978) over the n samples,
//   n ln(RSS_1 / RSS_2) > 6 ln n,
// the two modes stay 15% apart in frequency (closer ones are seen as one), and
// both modes' zetas pass the rules the one-mode fit's must pass
// (DampingFitOptions). Otherwise the result is the one-mode fit, unchanged. The
// BIC assumes white residuals: a response the model does not describe (a
// nonlinearity, coloured noise) can earn a second mode that only absorbs the misfit.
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
  // residual) that still counts as determined; for the second mode too.
  double max_relative_uncertainty = 0.1;
  // Least share of the response's variance (about its offset and drift) the mode(s) must explain.
  double min_explained = 0.8;
  // Damping ratios above this are not an oscillation the data can time.
  double max_zeta = 0.95;
  // 1: one damped mode only (the fit as it was before the second mode); 2: look for a second.
  int max_modes = 2;
};

struct DampingFit {
  // One damped mode of the fit.
  struct Mode {
    double damping_ratio = NAN;     // zeta [-]
    double omega_d = NAN;           // damped frequency [rad/s]
    double sigma = NAN;             // decay rate [1/s]
    double amplitude = NAN;         // sqrt(a^2 + b^2) at t0, in y's unit
    double zeta_uncertainty = NAN;  // 1-sigma [-]
  };
  // The dominant mode (the larger amplitude when there are two).
  double damping_ratio = NAN;   // zeta [-]; NaN when not determined (see `reason`)
  double omega_d = NAN;         // damped frequency found [rad/s]
  double sigma = NAN;           // decay rate [1/s]
  double amplitude = NAN;       // sqrt(a^2 + b^2) at t0, in y's unit
  double offset = NAN;          // c0, in y's unit
  double zeta_uncertainty = NAN;  // 1-sigma [-]
  double explained = NAN;       // share of the variance about offset and drift the mode(s) explain [-]
  int samples = 0;
  std::string reason;           // why zeta is NaN ("" when determined)
  // Not determined because the response decays without an oscillation the data can time: one mode
  // explains it, with zeta above max_zeta (or its frequency run to zero), decayed below 5% by the
  // end (sigma span > 3: not the first stretch of a slow mode). What the data say is
  // then zeta >= max_zeta, a bound the studies use (the damping gain's lower bound).
  bool aperiodic = false;
  // The second mode, when the data justify it (then both zetas are determined and
  // `explained` is both modes'); the dominant one above is then from the joint fit.
  bool has_second = false;
  Mode second;                  // NaN unless has_second
  std::string second_reason;    // why there is no second mode ("" when there is)
  bool determined() const { return std::isfinite(damping_ratio); }
};

// Fits y(t) for t >= t0 (t ascending, the same length as y).
DampingFit FitDampedMode(const std::vector<double>& t, const std::vector<double>& y, double t0,
                         const DampingFitOptions& options = {});

}  // namespace crane::metrics
