#include "metrics/damping.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace crane::metrics {
namespace {

// The samples after t0, as tau = t - t0 and y.
struct Series {
  Eigen::VectorXd tau, y;
  double span = 0.0;  // [s]
};

// The best linear coefficients (c0, c1, a, b) for a given (sigma, w), and the residual.
struct Projection {
  Eigen::Vector4d c;
  Eigen::VectorXd residual;
  double cost = INFINITY;  // sum of squared residuals
};

Projection Project(const Series& s, double sigma, double w) {
  const Eigen::Index n = s.tau.size();
  Eigen::MatrixXd basis(n, 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tau = s.tau(i), env = std::exp(-sigma * tau);
    basis(i, 0) = 1.0;
    basis(i, 1) = tau / s.span;  // drift, scaled for conditioning
    basis(i, 2) = env * std::cos(w * tau);
    basis(i, 3) = env * std::sin(w * tau);
  }
  Projection p;
  // Normal equations: y is centred and the basis scaled, so a 4x4 LDLT loses nothing that matters.
  const Eigen::Matrix4d gram = basis.transpose() * basis;
  p.c = gram.ldlt().solve(basis.transpose() * s.y);
  p.residual = s.y - basis * p.c;
  p.cost = p.residual.squaredNorm();
  if (!std::isfinite(p.cost)) p.cost = INFINITY;
  return p;
}

// The same cost by the normal equations (4x4), for the coarse grid's many points.
double GridCost(const Series& s, double sigma, double w) {
  Eigen::Matrix4d gram = Eigen::Matrix4d::Zero();
  Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
  for (Eigen::Index i = 0; i < s.tau.size(); ++i) {
    const double tau = s.tau(i), env = std::exp(-sigma * tau);
    const Eigen::Vector4d phi(1.0, tau / s.span, env * std::cos(w * tau), env * std::sin(w * tau));
    gram.selfadjointView<Eigen::Lower>().rankUpdate(phi);
    rhs += phi * s.y(i);
  }
  const Eigen::Matrix4d full = gram.selfadjointView<Eigen::Lower>();
  const Eigen::Vector4d c = full.ldlt().solve(rhs);
  const double cost = s.y.squaredNorm() - c.dot(rhs);
  return std::isfinite(cost) ? cost : INFINITY;
}

// Every k-th sample, for the coarse grid.
Series Decimate(const Series& s, Eigen::Index max_samples) {
  const Eigen::Index k = std::max<Eigen::Index>(1, s.tau.size() / max_samples);
  Series d;
  d.span = s.span;
  const Eigen::Index n = (s.tau.size() + k - 1) / k;
  d.tau.resize(n);
  d.y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) d.tau(i) = s.tau(i * k), d.y(i) = s.y(i * k);
  return d;
}

double Zeta(double sigma, double w) { return sigma / std::hypot(sigma, w); }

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
  if (tau.size() < 20) {
    f.reason = fmt::format("{} samples after t = {:.2f} s, fewer than 20", tau.size(), t0);
    return f;
  }
  s.tau = Eigen::Map<Eigen::VectorXd>(tau.data(), tau.size());
  s.y = Eigen::Map<Eigen::VectorXd>(val.data(), val.size());
  const double mean = s.y.mean();  // taken out for the normal equations' sake, put back in the offset
  s.y.array() -= mean;
  s.span = std::max(s.tau(s.tau.size() - 1), 1e-9);
  const double dt = s.span / static_cast<double>(tau.size() - 1);

  // The variance about offset and drift alone: what the mode has to explain.
  Eigen::MatrixXd line(s.tau.size(), 2);
  line.col(0).setOnes();
  line.col(1) = s.tau / s.span;
  const double var0 = (s.y - line * line.colPivHouseholderQr().solve(s.y)).squaredNorm();
  if (!(var0 > 0.0)) {
    f.reason = "the response does not move";
    return f;
  }

  // Coarse grid over the damped frequency (half a cycle in the window up to a
  // quarter of the sampling rate) and zeta, on at most 600 samples.
  const Series coarse = Decimate(s, 600);
  const double w_lo = 0.5 * M_PI / s.span, w_hi = std::min(0.25 * M_PI / dt, 1000.0);
  const double zetas[] = {0.003, 0.01, 0.03, 0.06, 0.1, 0.15, 0.22, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  double best = INFINITY, p_sigma = 0.0, p_w = 0.0;
  constexpr int kGrid = 240;
  for (int i = 0; i < kGrid; ++i) {
    const double w = w_lo * std::pow(w_hi / w_lo, i / (kGrid - 1.0));
    for (double z : zetas) {
      const double sigma = z * w / std::sqrt(1.0 - z * z);
      const double c = GridCost(coarse, sigma, w);
      if (c < best) best = c, p_sigma = sigma, p_w = w;
    }
  }

  // Levenberg-Marquardt on (ln sigma, ln w) with the projected residual; the
  // Jacobian by central differences (Kaufman's simplification of VarPro's).
  Eigen::Vector2d p(std::log(p_sigma), std::log(p_w));
  auto residual = [&](const Eigen::Vector2d& q) { return Project(s, std::exp(q(0)), std::exp(q(1))); };
  auto jacobian = [&](const Eigen::Vector2d& q) {
    Eigen::MatrixXd jac(s.tau.size(), 2);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d a = q, b = q;
      const double h = 1e-6;
      a(k) += h, b(k) -= h;
      jac.col(k) = (residual(a).residual - residual(b).residual) / (2.0 * h);
    }
    return jac;
  };
  Projection cur = residual(p);
  double lambda = 1e-3;
  for (int it = 0; it < 100; ++it) {
    const Eigen::MatrixXd jac = jacobian(p);
    const Eigen::Matrix2d jtj = jac.transpose() * jac;
    const Eigen::Vector2d g = jac.transpose() * cur.residual;
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::Matrix2d a = jtj;
      a.diagonal() *= 1.0 + lambda;
      const Eigen::Vector2d step = -a.ldlt().solve(g);
      const Eigen::Vector2d q = p + step;
      if (!q.allFinite()) {
        lambda *= 10.0;
        continue;
      }
      const Projection next = residual(q);
      if (next.cost < cur.cost) {
        const double gain = (cur.cost - next.cost) / std::max(cur.cost, 1e-300);
        p = q, cur = next, lambda = std::max(lambda / 10.0, 1e-12), improved = true;
        if (gain < 1e-10) it = 100;  // converged
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }

  const double sigma = std::exp(p(0)), w = std::exp(p(1));
  f.sigma = sigma;
  f.omega_d = w;
  f.offset = cur.c(0) + mean;
  f.amplitude = std::hypot(cur.c(2), cur.c(3));
  f.explained = 1.0 - cur.cost / var0;
  const double zeta = Zeta(sigma, w);
  // Uncertainty: s^2 (J^T J)^-1 on (ln sigma, ln w), through d zeta / d(ln sigma, ln w).
  const Eigen::MatrixXd jac = jacobian(p);
  const double s2 = cur.cost / std::max<double>(1.0, static_cast<double>(s.tau.size()) - 6.0);
  const Eigen::Matrix2d cov = s2 * (jac.transpose() * jac).inverse();
  const double r = std::hypot(sigma, w);
  const Eigen::Vector2d grad(sigma * w * w / (r * r * r), -sigma * w * w / (r * r * r));
  f.zeta_uncertainty = std::sqrt(std::max(0.0, grad.dot(cov * grad)));

  if (w * s.span < M_PI) {
    f.reason = fmt::format("less than half a cycle in the {:.2f} s after t = {:.2f} s (w = {:.3g} rad/s)", s.span, t0, w);
  } else if (f.explained < o.min_explained) {
    f.reason = fmt::format("one damped mode explains {:.0f}% of the response (at least {:.0f}% needed)",
                           100.0 * f.explained, 100.0 * o.min_explained);
  } else if (zeta > o.max_zeta) {
    f.reason = fmt::format("zeta {:.3f} is above {:.2f}: no oscillation to time", zeta, o.max_zeta);
  } else if (!(f.zeta_uncertainty <= o.max_relative_uncertainty * zeta)) {
    f.reason = fmt::format("zeta {:.3f} +- {:.3f}: the response does not determine it to {:.0f}%", zeta,
                           f.zeta_uncertainty, 100.0 * o.max_relative_uncertainty);
  } else {
    f.damping_ratio = zeta;
  }
  return f;
}

}  // namespace crane::metrics
