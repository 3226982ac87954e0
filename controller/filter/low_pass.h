// First-order low-pass, y += k (x - y) with k = T / (tau + T) (backward Euler of tau y' = x - y):
// the payload estimate's filter on the load pressure and the compression feedforward's two stages
// on the chamber pressures. The first sample after Reset sets the output, so a constant input
// (a static pressure) never shows as a step.
#pragma once

namespace crane::controller {

class LowPass {
 public:
  LowPass(double sample_time, double tau) : k_(sample_time / (tau + sample_time)) {}

  double Step(double x) {
    y_ = primed_ ? y_ + k_ * (x - y_) : x;
    primed_ = true;
    return y_;
  }
  void Reset() { primed_ = false; }
  bool primed() const { return primed_; }
  double value() const { return y_; }  // the last output (meaningless before the first Step)

 private:
  double k_;
  double y_ = 0.0;
  bool primed_ = false;
};

}  // namespace crane::controller
