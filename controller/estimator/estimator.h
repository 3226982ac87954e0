// Deflection estimator of section 3.6: a multilayer perceptron with 3 inputs
// (x_m, x_k, x_t [m]), 10 tanh hidden units and 2 tanh outputs (delta_x,
// delta_z [m]), with the input and output scaling of eq. 30-43. Fixed sizes:
// evaluating it allocates nothing.
//
// Deflection convention: delta = tip with payload - tip without, at the same
// cylinder positions (delta_z < 0: the tip sinks). The static compensator
// aims the unloaded tip at reference - delta.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>

namespace crane::controller {

inline constexpr int kInputs = 3, kHidden = 10, kOutputs = 2;

struct Network {
  Eigen::Matrix<double, kHidden, kInputs> w_h = Eigen::Matrix<double, kHidden, kInputs>::Zero();
  Eigen::Matrix<double, kHidden, 1> b_h = Eigen::Matrix<double, kHidden, 1>::Zero();
  Eigen::Matrix<double, kOutputs, kHidden> w_y = Eigen::Matrix<double, kOutputs, kHidden>::Zero();
  Eigen::Matrix<double, kOutputs, 1> b_y = Eigen::Matrix<double, kOutputs, 1>::Zero();
  // Eq. 31-32 and 42-43: the training data's ranges.
  Eigen::Vector3d x_min = Eigen::Vector3d::Zero(), x_max = Eigen::Vector3d::Ones();
  Eigen::Vector2d y_min = -Eigen::Vector2d::Ones(), y_max = Eigen::Vector2d::Ones();
};

// Intermediate values of one forward pass (eq. 30-39), for training.
struct Forward {
  Eigen::Vector3d s_x;
  Eigen::Matrix<double, kHidden, 1> h;
  Eigen::Vector2d y;    // tanh output in [-1, 1]
  Eigen::Vector2d s_y;  // scaled output [m]
};

Forward Propagate(const Network& n, const Eigen::Vector3d& x);

// Bad weights file (malformed, wrong version or sizes, not finite): the
// message names the file and the key.
class EstimatorFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What the file records about how the network was made.
struct TrainingInfo {
  std::string method;        // "levenberg-marquardt" or "backprop"
  std::string data;          // campaign file
  double payload_kg = 0.0;
  int training_points = 0, held_out_points = 0;
  double held_out_rms_mm = 0.0, held_out_max_mm = 0.0;
  double training_rms_mm = 0.0;
  int iterations = 0;
};

class DeflectionEstimator {
 public:
  static constexpr int kFormatVersion = 1;

  DeflectionEstimator() = default;
  DeflectionEstimator(Network n, TrainingInfo info) : net_(std::move(n)), info_(std::move(info)) {}

  // Estimated deflection [m] (x, z) at cylinder positions x [m].
  Eigen::Vector2d Estimate(const Eigen::Vector3d& x) const { return Propagate(net_, x).s_y; }

  const Network& network() const { return net_; }
  const TrainingInfo& info() const { return info_; }

  // Versioned JSON; Save writes atomically (temporary file, then rename).
  void Save(const std::string& path) const;
  static DeflectionEstimator Load(const std::string& path);  // throws EstimatorFileError
  std::string ToJson() const;
  static DeflectionEstimator FromJson(const std::string& text, const std::string& where);

 private:
  Network net_;
  TrainingInfo info_;
};

}  // namespace crane::controller
