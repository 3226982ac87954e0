// Deflection estimator of section 3.6: a multilayer perceptron with 3 inputs
// (x_m, x_k, x_t [m]), 10 tanh hidden units and 2 tanh outputs (delta_x,
// delta_z [m]), with the input and output scaling of eq. 30-43. Fixed sizes:
// evaluating it allocates nothing.
//
// Not in the paper: the estimate is the mean of an ensemble of such networks,
// each fitted from its own initial weights (one member is the paper's
// estimator). A single fit lands in one of many local minima, and which one
// depends on the seed: 0.77-0.97 mm of held-out RMS over ten seeds on the
// shipped campaign; the mean of 32 repeats within 3% (docs/controller.md).
//
// Deflection convention: delta = tip with payload - tip without, at the same
// cylinder positions (delta_z < 0: the tip sinks). The static compensator
// aims the unloaded tip at reference - delta.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"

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

// Payload from the main cylinder's load pressure (eq. 52), fitted from the
// same campaign: the static load pressure without payload, p0(x), and with
// the campaign's payload, p1(x), each a cubic polynomial of the scaled
// cylinder positions. At rest the load pressure grows linearly with the
// payload, so payload ~ m_train (p_L - p0) / (p1 - p0): the static
// compensator scales its estimate by that ratio (the deflection is linear
// in the payload, docs/model.md).
struct PayloadModel {
  static constexpr int kTerms = 20;  // 1, x, x^2, x^3 products of 3 inputs
  double payload_kg = 0.0;
  double area_ratio = 0.0;  // A_b / A_a of the main cylinder, for eq. 52
  Eigen::Vector3d x_min = Eigen::Vector3d::Zero(), x_max = Eigen::Vector3d::Ones();
  Eigen::Matrix<double, kTerms, 1> unloaded = Eigen::Matrix<double, kTerms, 1>::Zero();  // p0 [bar]
  Eigen::Matrix<double, kTerms, 1> loaded = Eigen::Matrix<double, kTerms, 1>::Zero();    // p1 [bar]

  static Eigen::Matrix<double, kTerms, 1> Basis(const Eigen::Vector3d& scaled);
  Eigen::Vector3d Scale(const Eigen::Vector3d& x) const;
  // Payload [kg] at positions x [m] for a static load pressure [bar].
  double Payload(const Eigen::Vector3d& x, double p_load_bar) const;
  // Its inverse: the static load pressure [bar] at positions x [m] with a payload [kg].
  double LoadPressure(const Eigen::Vector3d& x, double payload) const;
};

// What the file records about how the network was made.
struct TrainingInfo {
  std::string method;        // "levenberg-marquardt" or "backprop"
  std::string data;          // campaign file
  double payload_kg = 0.0;
  int training_points = 0, held_out_points = 0;
  double held_out_rms_mm = 0.0, held_out_max_mm = 0.0;
  double training_rms_mm = 0.0;
  int iterations = 0;  // of the longest member's fit
  int members = 0;
};

class DeflectionEstimator {
 public:
  static constexpr int kFormatVersion = 2;  // 2: an ensemble; 1 (one network) is still read
  static constexpr int kMaxMembers = 256;

  DeflectionEstimator() : members_(1) {}
  DeflectionEstimator(Network n, TrainingInfo info, std::optional<PayloadModel> payload = std::nullopt)
      : DeflectionEstimator(std::vector<Network>{std::move(n)}, std::move(info), std::move(payload)) {}
  // Members share the scaling of eq. 31-32 and 42-43 (std::invalid_argument otherwise, or when there are
  // none or more than kMaxMembers).
  DeflectionEstimator(std::vector<Network> members, TrainingInfo info,
                      std::optional<PayloadModel> payload = std::nullopt);

  // Estimated deflection [m] (x, z) at cylinder positions x [m]: the members' mean.
  Eigen::Vector2d Estimate(const Eigen::Vector3d& x) const {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    for (const Network& n : members_) sum += Propagate(n, x).s_y;
    return sum / static_cast<double>(members_.size());
  }

  const std::vector<Network>& members() const { return members_; }
  const TrainingInfo& info() const { return info_; }
  const std::optional<PayloadModel>& payload_model() const { return payload_; }
  // The same networks with other records (a command adds the file it trained on).
  DeflectionEstimator WithInfo(TrainingInfo info) const { return {members_, std::move(info), payload_}; }

  // Versioned JSON; Save writes atomically (temporary file, then rename).
  void Save(const std::string& path) const;
  // A bad file (missing, malformed, wrong version or sizes, not finite): InputError naming the
  // file and the key.
  static DeflectionEstimator Load(const std::string& path);
  std::string ToJson() const;
  static DeflectionEstimator FromJson(const std::string& text, const std::string& where);

 private:
  std::vector<Network> members_;
  TrainingInfo info_;
  std::optional<PayloadModel> payload_;
};

}  // namespace crane::controller
