#include "controller/estimator/training.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <random>

#include "core/parallel.h"

namespace crane::controller {
namespace {

// Scaling ranges of eq. 31-32 and 42-43 from the training points.
void SetScaling(Network& n, const std::vector<Sample>& points) {
  n.x_min = n.x_max = points.front().x;
  n.y_min = n.y_max = points.front().delta;
  for (const auto& s : points) {
    n.x_min = n.x_min.cwiseMin(s.x);
    n.x_max = n.x_max.cwiseMax(s.x);
    n.y_min = n.y_min.cwiseMin(s.delta);
    n.y_max = n.y_max.cwiseMax(s.delta);
  }
}

// Deterministic uniform numbers in [-1, 1] (mt19937's output is specified
// exactly; the distributions of <random> are not).
void RandomWeights(Network& n, unsigned seed) {
  std::mt19937 gen(seed);
  auto u = [&] { return static_cast<double>(gen()) / 4294967295.0 * 2.0 - 1.0; };
  for (int r = 0; r < kHidden; ++r)
    for (int c = 0; c < kInputs; ++c) n.w_h(r, c) = u() / std::sqrt(double(kInputs)) * 2.0;
  for (int r = 0; r < kOutputs; ++r)
    for (int c = 0; c < kHidden; ++c) n.w_y(r, c) = u() / std::sqrt(double(kHidden));
  n.b_h.setZero();
  n.b_y.setZero();
}

// Residuals [s_y - y (2 per point); sqrt(lambda / N) W_h] (so that half their
// squared norm is C* of eq. 50) and, if J is given, their Jacobian.
void Residuals(const Network& n, const std::vector<Sample>& pts, double lambda, Eigen::VectorXd& r,
               Eigen::MatrixXd* J) {
  const int N = static_cast<int>(pts.size());
  const int rows = 2 * N + kHidden * kInputs;
  r.resize(rows);
  if (J) J->setZero(rows, kParameters);
  const Eigen::Vector2d c = 0.5 * (n.y_max - n.y_min);
  const int off_bh = kHidden * kInputs, off_wy = off_bh + kHidden, off_by = off_wy + kOutputs * kHidden;
  for (int i = 0; i < N; ++i) {
    const Forward f = Propagate(n, pts[i].x);
    for (int o = 0; o < kOutputs; ++o) {
      const int row = 2 * i + o;
      r(row) = f.s_y(o) - pts[i].delta(o);
      if (!J) continue;
      const double g = c(o) * (1.0 - f.y(o) * f.y(o));
      for (int j = 0; j < kHidden; ++j) {
        (*J)(row, off_wy + o * kHidden + j) = g * f.h(j);
        const double gh = g * n.w_y(o, j) * (1.0 - f.h(j) * f.h(j));
        (*J)(row, off_bh + j) = gh;
        for (int k = 0; k < kInputs; ++k) (*J)(row, j * kInputs + k) = gh * f.s_x(k);
      }
      (*J)(row, off_by + o) = g;
    }
  }
  const double w = std::sqrt(lambda / N);
  for (int j = 0; j < kHidden; ++j)
    for (int k = 0; k < kInputs; ++k) {
      r(2 * N + j * kInputs + k) = w * n.w_h(j, k);
      if (J) (*J)(2 * N + j * kInputs + k, j * kInputs + k) = w;
    }
}

Network LevenbergMarquardt(Network n, const std::vector<Sample>& pts, double lambda, int iterations, int* used) {
  Eigen::VectorXd r, r_new;
  Eigen::MatrixXd J;
  Residuals(n, pts, lambda, r, &J);
  double cost = 0.5 * r.squaredNorm();
  double mu = 1e-3;
  int it = 0;
  for (; it < iterations; ++it) {
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool accepted = false;
    for (int tries = 0; tries < 12 && !accepted; ++tries) {
      Eigen::MatrixXd M = A;
      M.diagonal() += mu * A.diagonal() + Eigen::VectorXd::Constant(kParameters, 1e-12);
      const Eigen::VectorXd step = M.ldlt().solve(-g);
      Network trial = n;
      Unpack(Pack(n) + step, trial);
      Residuals(trial, pts, lambda, r_new, nullptr);
      const double c_new = 0.5 * r_new.squaredNorm();
      if (std::isfinite(c_new) && c_new < cost) {
        const double gain = (cost - c_new) / cost;
        n = trial;
        cost = c_new;
        mu = std::max(mu / 3.0, 1e-12);
        accepted = true;
        if (gain < 1e-12) it = iterations;  // converged
      } else {
        mu *= 4.0;
      }
    }
    if (!accepted) break;
    Residuals(n, pts, lambda, r, &J);
  }
  if (used) *used = std::min(it, iterations);
  return n;
}

}  // namespace

FitError Evaluate(const DeflectionEstimator& e, const std::vector<Sample>& points) {
  FitError f;
  if (points.empty()) return f;
  double sum = 0.0;
  for (const auto& s : points) {
    const double err = (e.Estimate(s.x) - s.delta).norm() * 1000.0;
    sum += err * err;
    f.max_mm = std::max(f.max_mm, err);
  }
  f.rms_mm = std::sqrt(sum / points.size());
  return f;
}

Eigen::VectorXd Pack(const Network& n) {
  Eigen::VectorXd p(kParameters);
  int k = 0;
  for (int r = 0; r < kHidden; ++r)
    for (int c = 0; c < kInputs; ++c) p(k++) = n.w_h(r, c);
  for (int r = 0; r < kHidden; ++r) p(k++) = n.b_h(r);
  for (int r = 0; r < kOutputs; ++r)
    for (int c = 0; c < kHidden; ++c) p(k++) = n.w_y(r, c);
  for (int r = 0; r < kOutputs; ++r) p(k++) = n.b_y(r);
  return p;
}

void Unpack(const Eigen::VectorXd& p, Network& n) {
  int k = 0;
  for (int r = 0; r < kHidden; ++r)
    for (int c = 0; c < kInputs; ++c) n.w_h(r, c) = p(k++);
  for (int r = 0; r < kHidden; ++r) n.b_h(r) = p(k++);
  for (int r = 0; r < kOutputs; ++r)
    for (int c = 0; c < kHidden; ++c) n.w_y(r, c) = p(k++);
  for (int r = 0; r < kOutputs; ++r) n.b_y(r) = p(k++);
}

double Cost(const Network& n, const std::vector<Sample>& points, double lambda) {
  Eigen::VectorXd r;
  Residuals(n, points, lambda, r, nullptr);
  return 0.5 * r.squaredNorm();
}

Eigen::VectorXd CostGradient(const Network& n, const std::vector<Sample>& points, double lambda) {
  Eigen::VectorXd r;
  Eigen::MatrixXd J;
  Residuals(n, points, lambda, r, &J);
  return J.transpose() * r;
}

void BackpropStep(Network& n, const std::vector<Sample>& pts, double eta, double lambda) {
  const double N = static_cast<double>(pts.size());
  Eigen::Matrix<double, kOutputs, kHidden> dw_y = Eigen::Matrix<double, kOutputs, kHidden>::Zero();
  Eigen::Vector2d db_y = Eigen::Vector2d::Zero();
  Eigen::Matrix<double, kHidden, kInputs> dw_h = Eigen::Matrix<double, kHidden, kInputs>::Zero();
  Eigen::Matrix<double, kHidden, 1> db_h = Eigen::Matrix<double, kHidden, 1>::Zero();
  for (const auto& s : pts) {
    const Forward f = Propagate(n, s.x);
    const Eigen::Vector2d dy = (f.s_y - s.delta).cwiseProduct((1.0 - f.y.array().square()).matrix());  // eq. 45-47
    dw_y += dy * f.h.transpose();                                                                     // eq. 48-49
    db_y += dy;
    const Eigen::Matrix<double, kHidden, 1> dh =
        (n.w_y.transpose() * dy).cwiseProduct((1.0 - f.h.array().square()).matrix());
    dw_h += dh * f.s_x.transpose();
    db_h += dh;
  }
  n.w_y -= eta * dw_y / N;
  n.b_y -= eta * db_y / N;
  n.w_h -= eta * (dw_h / N + lambda * n.w_h);  // eq. 51
  n.b_h -= eta * db_h / N;
}

DeflectionEstimator Train(const std::vector<Sample>& train, const std::vector<Sample>& held_out,
                          const TrainingOptions& o) {
  if (train.size() < 2) throw std::invalid_argument("training needs at least two points");
  if (o.members < 1 || o.members > DeflectionEstimator::kMaxMembers) {
    throw std::invalid_argument(
        fmt::format("members: {} is not in [1, {}]", o.members, DeflectionEstimator::kMaxMembers));
  }
  Network base;
  SetScaling(base, train);
  const bool lm = o.method == TrainingMethod::kLevenbergMarquardt;
  const int iterations = o.iterations > 0 ? o.iterations : (lm ? 400 : 300000);
  const int restarts = lm ? std::max(1, o.restarts) : 1;
  // Each member's initial weights come from its own seed, so the members and
  // their mean do not depend on the number of threads.
  std::vector<Network> members(o.members, base);
  std::vector<int> used(o.members, 0);
  ParallelFor(o.members, o.jobs, [&](int m, int) {
    double best_cost = INFINITY;
    for (int k = 0; k < restarts; ++k) {
      Network n = base;
      RandomWeights(n, o.seed + 7919u * static_cast<unsigned>(k) + 104729u * static_cast<unsigned>(m));
      int it = 0;
      if (lm) {
        n = LevenbergMarquardt(n, train, o.lambda, iterations, &it);
      } else {
        for (it = 0; it < iterations; ++it) BackpropStep(n, train, o.eta, o.lambda);
      }
      const double c = Cost(n, train, o.lambda);
      if (k == 0 || c < best_cost) {
        best_cost = c;
        members[m] = n;
        used[m] = it;
      }
    }
  });
  TrainingInfo info;
  info.method = lm ? "levenberg-marquardt" : "backprop";
  info.training_points = static_cast<int>(train.size());
  info.held_out_points = static_cast<int>(held_out.size());
  info.iterations = *std::max_element(used.begin(), used.end());
  info.members = o.members;
  std::optional<PayloadModel> payload;
  if (o.payload_kg > 0) payload = FitPayloadModel(train, o.payload_kg, o.area_ratio);
  DeflectionEstimator e(members, info);
  const FitError tr = Evaluate(e, train), ho = Evaluate(e, held_out);
  info.training_rms_mm = tr.rms_mm;
  info.held_out_rms_mm = ho.rms_mm;
  info.held_out_max_mm = ho.max_mm;
  return DeflectionEstimator(std::move(members), info, payload);
}

PayloadModel FitPayloadModel(const std::vector<Sample>& train, double payload_kg, double area_ratio) {
  PayloadModel m;
  m.payload_kg = payload_kg;
  m.area_ratio = area_ratio;
  m.x_min = m.x_max = train.front().x;
  for (const auto& s : train) m.x_min = m.x_min.cwiseMin(s.x), m.x_max = m.x_max.cwiseMax(s.x);
  Eigen::MatrixXd A(train.size(), PayloadModel::kTerms);
  Eigen::VectorXd b0(train.size()), b1(train.size());
  for (size_t i = 0; i < train.size(); ++i) {
    if (!std::isfinite(train[i].p_load_unloaded_bar) || !std::isfinite(train[i].p_load_loaded_bar)) {
      throw std::invalid_argument("the campaign has no main-cylinder pressures for the payload model");
    }
    A.row(i) = PayloadModel::Basis(m.Scale(train[i].x)).transpose();
    b0(i) = train[i].p_load_unloaded_bar;
    b1(i) = train[i].p_load_loaded_bar;
  }
  const auto qr = A.colPivHouseholderQr();
  m.unloaded = qr.solve(b0);
  m.loaded = qr.solve(b1);
  return m;
}

}  // namespace crane::controller
