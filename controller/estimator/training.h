// Training the deflection estimator (section 3.6.2) from measured points:
// the paper's backpropagation with L2 regularization (eq. 44-51) and a
// Levenberg-Marquardt fit of the same regularized cost (the default: the
// same or lower error in a fraction of the time).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "controller/estimator/estimator.h"
#include "controller/paper_parameters.h"

namespace crane::controller {

struct Sample {
  Eigen::Vector3d x;      // cylinder positions [m]
  Eigen::Vector2d delta;  // measured deflection (x, z) [m]
  double p_load_unloaded_bar = NAN, p_load_loaded_bar = NAN;  // main load pressure (eq. 52) at rest [bar]
};

enum class TrainingMethod { kLevenbergMarquardt, kBackprop };

struct TrainingOptions {
  TrainingMethod method = TrainingMethod::kLevenbergMarquardt;
  int iterations = 0;       // 0: 400 (Levenberg-Marquardt) or 300000 (backprop, the paper's)
  double eta = 1.0;         // learning rate (backprop), section 3.6.3
  double lambda = 1e-4;     // L2 regularization of W_h, eq. 50-51
  unsigned seed = 1;        // initial weights (deterministic)
  // The ensemble's size (estimator.h): each member fitted from its own
  // initial weights; 1 is the paper's single network.
  int members = 32;
  int restarts = 1;         // Levenberg-Marquardt: each member the best (by its cost) of this many initial weights
  int jobs = 0;             // threads fitting members (0: one per core); the result does not depend on it
  // > 0: also fit the payload model from the samples' pressures, for this
  // payload [kg] and main-cylinder area ratio (A_b / A_a; 160/100 mm).
  double payload_kg = 0.0;
  double area_ratio = kMainAreaRatio;
};

struct FitError {
  double rms_mm = 0.0;  // root mean square of |estimate - measured| over the points [mm]
  double max_mm = 0.0;
};
FitError Evaluate(const DeflectionEstimator& e, const std::vector<Sample>& points);

// Fits the network to `train` (scaling ranges from it, eq. 31-32, 42-43);
// the returned estimator's info has the errors on `held_out`.
DeflectionEstimator Train(const std::vector<Sample>& train, const std::vector<Sample>& held_out,
                          const TrainingOptions& options);

// The payload model (estimator.h) from the samples' load pressures, least squares.
PayloadModel FitPayloadModel(const std::vector<Sample>& train, double payload_kg, double area_ratio);

// The network's weights as one vector (W_h row by row, b_h, W_y row by row, b_y).
inline constexpr int kParameters = kHidden * kInputs + kHidden + kOutputs * kHidden + kOutputs;
Eigen::VectorXd Pack(const Network& n);
void Unpack(const Eigen::VectorXd& p, Network& n);  // keeps n's scaling

// The regularized cost C* of eq. 50 over the points, and its exact gradient.
double Cost(const Network& n, const std::vector<Sample>& points, double lambda);
Eigen::VectorXd CostGradient(const Network& n, const std::vector<Sample>& points, double lambda);

// One update of the paper's backpropagation, eq. 45-51 as written (eq. 45
// takes dC/dy = s_y - y_training, without the output scaling; eq. 51
// regularizes W_h with lambda W_h).
void BackpropStep(Network& n, const std::vector<Sample>& points, double eta, double lambda);

}  // namespace crane::controller
