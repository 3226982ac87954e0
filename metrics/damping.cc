#include "metrics/damping.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace crane::metrics {
namespace {

using Eigen::ArrayXd;
using Eigen::Index;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A second mode closer than this (relative) in frequency to the first is the first one again.
constexpr double kSeparation = 0.15;

// The samples after t0, as tau = t - t0 and y.
struct Series {
  VectorXd tau, y;
  double span = 0.0;  // [s]
  double step = 0.0;  // the sampling interval when it is uniform (to 1e-6 of itself), else 0 [s]
};

double UniformStep(const VectorXd& tau) {
  const Index n = tau.size();
  if (n < 2) return 0.0;
  const double h = (tau(n - 1) - tau(0)) / static_cast<double>(n - 1);
  for (Index i = 0; i < n; ++i)
    if (!(std::abs(tau(i) - tau(0) - static_cast<double>(i) * h) <= 1e-6 * h)) return 0.0;
  return h;
}

// e^{-sigma tau} cos(w tau) and e^{-sigma tau} sin(w tau) on the samples. On uniform ones each
// sample is the last one turned and shrunk by one step, taken exactly again every 32 samples
// (a relative error near 1e-14): an exp, a cos and a sin per sample were most of the fit's time.
void Damped(const Series& s, double sigma, double w, VectorXd& c, VectorXd& sn) {
  constexpr Index kExact = 32;
  const Index n = s.tau.size();
  c.resize(n);
  sn.resize(n);
  const double rho = std::exp(-sigma * s.step), cw = rho * std::cos(w * s.step), sw = rho * std::sin(w * s.step);
  for (Index j = 0; j < n; ++j) {
    if (s.step <= 0.0 || j % kExact == 0) {
      const double e = std::exp(-sigma * s.tau(j));
      c(j) = e * std::cos(w * s.tau(j));
      sn(j) = e * std::sin(w * s.tau(j));
    } else {
      c(j) = c(j - 1) * cw - sn(j - 1) * sw;
      sn(j) = sn(j - 1) * cw + c(j - 1) * sw;
    }
  }
}

// The best linear coefficients c = (c0, c1, a1, b1, a2, b2, ...) for the nonlinear parameters
// theta = (ln sigma1, ln w1, ln sigma2, ln w2, ...), the residual and its Jacobian in theta.
struct Projection {
  VectorXd c, residual;
  MatrixXd jacobian;
  double cost = INFINITY;  // sum of squared residuals
};

Projection Project(const Series& s, const VectorXd& theta) {
  const Index n = s.tau.size(), modes = theta.size() / 2, p = 2 + 2 * modes;
  MatrixXd basis(n, p);
  basis.col(0).setOnes();
  basis.col(1) = s.tau / s.span;  // drift, scaled for conditioning
  VectorXd cs, sn;
  for (Index m = 0; m < modes; ++m) {
    Damped(s, std::exp(theta(2 * m)), std::exp(theta(2 * m + 1)), cs, sn);
    basis.col(2 + 2 * m) = cs;
    basis.col(3 + 2 * m) = sn;
  }
  // QR rather than normal equations: two modes' columns can be far from orthogonal.
  const Eigen::HouseholderQR<MatrixXd> qr(basis);
  const MatrixXd q = qr.householderQ() * MatrixXd::Identity(n, p);
  const auto r = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const VectorXd qy = q.transpose() * s.y;
  Projection out;
  out.c = r.solve(qy);
  out.residual = s.y - q * qy;
  out.cost = out.residual.squaredNorm();
  if (!std::isfinite(out.cost) || !out.c.allFinite()) {
    out.cost = INFINITY;
    return out;
  }
  // Golub & Pereyra's Jacobian of the projected residual, exact:
  //   J_k = -(I - Q Q^T) D_k c - Q R^-T D_k^T r,  D_k = d basis / d theta_k.
  out.jacobian.resize(n, 2 * modes);
  for (Index m = 0; m < modes; ++m) {
    const double sigma = std::exp(theta(2 * m)), w = std::exp(theta(2 * m + 1));
    const ArrayXd cs = basis.col(2 + 2 * m).array(), sn = basis.col(3 + 2 * m).array(), tau = s.tau.array();
    for (int k = 0; k < 2; ++k) {
      // d/d ln sigma: -sigma tau (cos, sin); d/d ln w: w tau (-sin, cos).
      const VectorXd dcos = k == 0 ? VectorXd(-sigma * tau * cs) : VectorXd(-w * tau * sn);
      const VectorXd dsin = k == 0 ? VectorXd(-sigma * tau * sn) : VectorXd(w * tau * cs);
      const VectorXd dc = out.c(2 + 2 * m) * dcos + out.c(3 + 2 * m) * dsin;
      VectorXd dtr = VectorXd::Zero(p);
      dtr(2 + 2 * m) = dcos.dot(out.residual);
      dtr(3 + 2 * m) = dsin.dot(out.residual);
      out.jacobian.col(2 * m + k) = q * (q.transpose() * dc - r.transpose().solve(dtr)) - dc;
    }
  }
  return out;
}

// Levenberg-Marquardt on theta from its start, on the projected residual.
Projection Refine(const Series& s, VectorXd& theta) {
  Projection cur = Project(s, theta);
  double lambda = 1e-3;
  for (int it = 0; it < 100 && std::isfinite(cur.cost); ++it) {
    const MatrixXd jtj = cur.jacobian.transpose() * cur.jacobian;
    const VectorXd g = cur.jacobian.transpose() * cur.residual;
    bool improved = false, converged = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      MatrixXd a = jtj;
      a.diagonal() *= 1.0 + lambda;
      const VectorXd next_theta = theta - a.ldlt().solve(g);
      if (!next_theta.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      Projection next = Project(s, next_theta);
      if (next.cost < cur.cost) {
        converged = (cur.cost - next.cost) / std::max(cur.cost, 1e-300) < 1e-10;
        theta = next_theta, cur = std::move(next), lambda = std::max(lambda / 10.0, 1e-12), improved = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved || converged) break;
  }
  return cur;
}

// Every k-th sample, for the coarse grid.
Series Decimate(const Series& s, Index max_samples) {
  const Index k = std::max<Index>(1, s.tau.size() / max_samples);
  Series d;
  d.span = s.span;
  const Index n = (s.tau.size() + k - 1) / k;
  d.tau.resize(n);
  d.y.resize(n);
  for (Index i = 0; i < n; ++i) d.tau(i) = s.tau(i * k), d.y(i) = s.y(i * k);
  d.step = UniformStep(d.tau);
  return d;
}

// e^{-sigma tau} on the samples. Uniform ones take it by powers of one factor (eight chains
// for speed, a relative error near 1e-14 at the grid's samples): the grid's cost is otherwise its exps.
void Envelope(const Series& s, double sigma, ArrayXd& env) {
  constexpr Index kChains = 8;
  const Index n = s.tau.size();
  if (s.step <= 0.0 || n <= kChains) {
    env = (-sigma * s.tau.array()).exp();
    return;
  }
  env.resize(n);
  env.head(kChains) = (-sigma * s.tau.head(kChains).array()).exp();
  const double factor = std::exp(-sigma * s.step * kChains);
  for (Index j = kChains; j < n; ++j) env(j) = env(j - kChains) * factor;
}

// The coarse grid: damped frequencies (half a cycle in the window up to a quarter of the
// sampling rate) with their cosines and sines on the coarse samples, computed once for both
// searches, and the damping ratios.
struct Grid {
  VectorXd w;
  MatrixXd cos, sin;  // samples x frequencies
  static constexpr double kZetas[] = {0.003, 0.01, 0.03, 0.06, 0.1, 0.15, 0.22, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
};

Grid MakeGrid(const Series& coarse, double w_lo, double w_hi) {
  constexpr int kFrequencies = 240;
  Grid g;
  g.w.resize(kFrequencies);
  g.cos.resize(coarse.tau.size(), kFrequencies);
  g.sin.resize(coarse.tau.size(), kFrequencies);
  VectorXd cs, sn;
  for (int i = 0; i < kFrequencies; ++i) {
    g.w(i) = w_lo * std::pow(w_hi / w_lo, i / (kFrequencies - 1.0));
    Damped(coarse, 0.0, g.w(i), cs, sn);
    g.cos.col(i) = cs;
    g.sin.col(i) = sn;
  }
  return g;
}

// The grid point (ln sigma, ln w) of one more mode that best fits the coarse samples beside
// the columns `fixed` (offset, drift and any modes already found), skipping frequencies within
// kSeparation of `w_taken` (0: none). The cost is the residual after `fixed` less what the
// mode's two columns, made orthogonal to `fixed`, take from it.
bool SearchGrid(const Series& coarse, const Grid& grid, const MatrixXd& fixed, double w_taken, Eigen::Vector2d& best) {
  const Eigen::HouseholderQR<MatrixXd> qr(fixed);
  const MatrixXd qf = qr.householderQ() * MatrixXd::Identity(fixed.rows(), fixed.cols());
  const VectorXd r = coarse.y - qf * (qf.transpose() * coarse.y);
  ArrayXd env;
  double most = 0.0;
  for (Index i = 0; i < grid.w.size(); ++i) {
    const double w = grid.w(i);
    if (w_taken > 0.0 && std::abs(w - w_taken) < kSeparation * w_taken) continue;
    for (double z : Grid::kZetas) {
      const double sigma = z * w / std::sqrt(1.0 - z * z);
      Envelope(coarse, sigma, env);
      const VectorXd gc = env * grid.cos.col(i).array(), gs = env * grid.sin.col(i).array();
      // Matrix-vector products and dots: these sizes are too small for Eigen's GEMM to pay.
      const VectorXd uc = qf.transpose() * gc, us = qf.transpose() * gs;
      const double h00 = gc.squaredNorm() - uc.squaredNorm(), h11 = gs.squaredNorm() - us.squaredNorm();
      const double h01 = gc.dot(gs) - uc.dot(us);
      const double b0 = gc.dot(r), b1 = gs.dot(r);  // r is orthogonal to `fixed` already
      const double det = h00 * h11 - h01 * h01;
      if (!(det > 1e-12 * h00 * h11)) continue;  // (nearly) in the span of `fixed`
      const double taken = (h11 * b0 * b0 - 2.0 * h01 * b0 * b1 + h00 * b1 * b1) / det;
      if (taken > most) most = taken, best = Eigen::Vector2d(std::log(sigma), std::log(w));
    }
  }
  return most > 0.0;
}

// A fit of one or two modes: their parameters (dominant first) and what is known of them.
struct Candidate {
  Projection proj;
  std::vector<DampingFit::Mode> modes;
};

Candidate Describe(const Series& s, const VectorXd& theta, Projection proj) {
  Candidate c;
  const Index modes = theta.size() / 2;
  // Covariance s^2 (J^T J)^-1 of theta, the residual's variance over n less all parameters.
  const double dof = std::max(1.0, static_cast<double>(s.tau.size()) - static_cast<double>(2 + 4 * modes));
  const MatrixXd cov = proj.cost / dof * (proj.jacobian.transpose() * proj.jacobian).inverse();
  for (Index m = 0; m < modes; ++m) {
    DampingFit::Mode mode;
    mode.sigma = std::exp(theta(2 * m));
    mode.omega_d = std::exp(theta(2 * m + 1));
    const double r = std::hypot(mode.sigma, mode.omega_d);
    mode.damping_ratio = mode.sigma / r;
    mode.amplitude = std::hypot(proj.c(2 + 2 * m), proj.c(3 + 2 * m));
    // zeta times the sd of ln zeta, through d ln zeta / d(ln sigma, ln w) = (w/r)^2 (1, -1) and
    // the mode's block of the covariance: as zeta -> 0 the sd stays large where the data do
    // not see sigma, rather than vanishing with zeta (which made 0 +- 0 a determined zeta).
    const double d = mode.omega_d * mode.omega_d / (r * r);
    const Eigen::Vector2d grad(d, -d);
    const double var = grad.dot(cov.block<2, 2>(2 * m, 2 * m) * grad);  // NaN when J^T J is singular
    mode.zeta_uncertainty = std::isnan(var) ? NAN : mode.damping_ratio * std::sqrt(std::max(0.0, var));
    c.modes.push_back(mode);
  }
  std::stable_sort(c.modes.begin(), c.modes.end(),
                   [](const DampingFit::Mode& a, const DampingFit::Mode& b) { return a.amplitude > b.amplitude; });
  c.proj = std::move(proj);
  return c;
}

// Why the mode's zeta is not determined ("" when it is), given the share the fit explains.
std::string Undetermined(const DampingFit::Mode& m, double explained, int modes, const Series& s, double t0,
                         const DampingFitOptions& o) {
  if (m.omega_d * s.span < M_PI)
    return fmt::format("less than half a cycle in the {:.2f} s after t = {:.2f} s (w = {:.3g} rad/s)", s.span, t0,
                       m.omega_d);
  // Above half the Nyquist frequency (the grid searches up to a quarter) the samples cannot tell the
  // mode from its aliases: Levenberg-Marquardt can walk off to one (seen: 8e10 rad/s, zeta 6e-11).
  const double nyquist = M_PI * static_cast<double>(s.tau.size() - 1) / s.span;
  if (!(m.omega_d <= 0.5 * nyquist))
    return fmt::format("w = {:.3g} rad/s is above half the samples' Nyquist frequency ({:.3g} rad/s): an alias, "
                       "not a mode", m.omega_d, nyquist);
  if (explained < o.min_explained)
    return fmt::format("{} explain{} {:.0f}% of the response (at least {:.0f}% needed)",
                       modes == 1 ? "one damped mode" : "two damped modes", modes == 1 ? "s" : "", 100.0 * explained,
                       100.0 * o.min_explained);
  if (m.damping_ratio > o.max_zeta)
    return fmt::format("zeta {:.3f} is above {:.2f}: no oscillation to time", m.damping_ratio, o.max_zeta);
  if (!(m.zeta_uncertainty <= o.max_relative_uncertainty * m.damping_ratio))
    return fmt::format("zeta {:.3f} +- {:.3f}: the response does not determine it to {:.0f}%", m.damping_ratio,
                       m.zeta_uncertainty, 100.0 * o.max_relative_uncertainty);
  return "";
}

void SetPrimary(DampingFit& f, const DampingFit::Mode& m) {
  f.omega_d = m.omega_d, f.sigma = m.sigma, f.amplitude = m.amplitude, f.zeta_uncertainty = m.zeta_uncertainty;
}

// The mode's two columns on the series' samples.
void ModeColumns(const Series& s, double sigma, double w, MatrixXd& out, Index col) {
  VectorXd cs, sn;
  Damped(s, sigma, w, cs, sn);
  out.col(col) = cs;
  out.col(col + 1) = sn;
}

}  // namespace

DampingFit FitDampedMode(const std::vector<double>& t, const std::vector<double>& y, double t0,
                         const DampingFitOptions& o) {
  DampingFit f;
  Series s;
  std::vector<double> tau, val;
  for (size_t i = 0; i < t.size() && i < y.size(); ++i) {
    if (t[i] >= t0 && std::isfinite(t[i]) && std::isfinite(y[i])) tau.push_back(t[i] - t0), val.push_back(y[i]);
  }
  f.samples = static_cast<int>(tau.size());
  f.second_reason = o.max_modes < 2 ? "max_modes is 1" : "no first mode";
  if (tau.size() < 20) {
    f.reason = fmt::format("{} samples after t = {:.2f} s, fewer than 20", tau.size(), t0);
    return f;
  }
  s.tau = Eigen::Map<VectorXd>(tau.data(), tau.size());
  s.y = Eigen::Map<VectorXd>(val.data(), val.size());
  const double mean = s.y.mean();  // taken out for conditioning, put back in the offset
  s.y.array() -= mean;
  s.span = std::max(s.tau(s.tau.size() - 1), 1e-9);
  s.step = UniformStep(s.tau);
  const double dt = s.span / static_cast<double>(tau.size() - 1);
  const Index n = s.tau.size();

  // The variance about offset and drift alone: what the modes have to explain.
  MatrixXd line(n, 2);
  line.col(0).setOnes();
  line.col(1) = s.tau / s.span;
  const double var0 = (s.y - line * line.colPivHouseholderQr().solve(s.y)).squaredNorm();
  if (!(var0 > 0.0)) {
    f.reason = "the response does not move";
    return f;
  }

  // One mode: the grid on at most 600 samples, then Levenberg-Marquardt on all of them.
  const Series coarse = Decimate(s, 600);
  const Grid grid = MakeGrid(coarse, 0.5 * M_PI / s.span, std::min(0.25 * M_PI / dt, 1000.0));
  MatrixXd fixed(coarse.tau.size(), 4);
  fixed.col(0).setOnes();
  fixed.col(1) = coarse.tau / s.span;
  Eigen::Vector2d start(0.0, std::log(grid.w(0)));
  SearchGrid(coarse, grid, fixed.leftCols(2), 0.0, start);
  VectorXd theta1 = start;
  Projection proj1 = Refine(s, theta1);
  if (!std::isfinite(proj1.cost)) {
    f.reason = "the fit did not converge";
    return f;
  }
  const Candidate one = Describe(s, theta1, std::move(proj1));
  f.offset = one.proj.c(0) + mean;
  f.explained = 1.0 - one.proj.cost / var0;
  SetPrimary(f, one.modes[0]);
  f.reason = Undetermined(one.modes[0], f.explained, 1, s, t0, o);
  if (f.reason.empty()) f.damping_ratio = one.modes[0].damping_ratio;
  // A decay the mode explains, faster than any oscillation the data can time, and seen through
  // (its envelope below e^-3 = 5% by the end: not the first stretch of a slow mode).
  f.aperiodic = !f.determined() && f.explained >= o.min_explained && one.modes[0].damping_ratio > o.max_zeta &&
                one.modes[0].sigma * s.span > 3.0;
  if (o.max_modes < 2) return f;

  // A second mode: the grid beside the first (held), then both refined together.
  const double sigma1 = std::exp(theta1(0)), w1 = std::exp(theta1(1));
  ModeColumns(coarse, sigma1, w1, fixed, 2);
  if (!SearchGrid(coarse, grid, fixed, w1, start)) {
    f.second_reason = "nothing left for a second mode";
    return f;
  }
  VectorXd theta2(4);
  theta2 << theta1, start;
  Projection proj2 = Refine(s, theta2);
  if (!std::isfinite(proj2.cost) || !(proj2.cost > 0.0)) {
    f.second_reason = "the two-mode fit did not converge";
    return f;
  }
  const double wa = std::exp(theta2(1)), wb = std::exp(theta2(3));
  if (std::abs(wa - wb) < kSeparation * std::min(wa, wb)) {
    f.second_reason = fmt::format("the two modes merged ({:.3g} and {:.3g} rad/s)", wa, wb);
    return f;
  }
  // BIC: 6 more parameters (4 linear, 2 nonlinear) must buy ln n each of n ln(RSS).
  const double gain = static_cast<double>(n) * std::log(one.proj.cost / proj2.cost);
  const double penalty = 6.0 * std::log(static_cast<double>(n));
  if (!(gain > penalty)) {
    f.second_reason =
        fmt::format("a second mode does not pay for its parameters (BIC gain {:.1f} < {:.1f})", gain, penalty);
    return f;
  }
  const Candidate two = Describe(s, theta2, std::move(proj2));
  const double explained2 = 1.0 - two.proj.cost / var0;
  for (int m = 0; m < 2; ++m) {
    const std::string why = Undetermined(two.modes[m], explained2, 2, s, t0, o);
    if (!why.empty()) {
      f.second_reason = fmt::format("with a second mode, the {} mode's {}", m == 0 ? "dominant" : "second", why);
      return f;
    }
  }
  f.offset = two.proj.c(0) + mean;
  f.explained = explained2;
  SetPrimary(f, two.modes[0]);
  f.damping_ratio = two.modes[0].damping_ratio;
  f.reason.clear();
  f.aperiodic = false;
  f.has_second = true;
  f.second = two.modes[1];
  f.second_reason.clear();
  return f;
}

}  // namespace crane::metrics
