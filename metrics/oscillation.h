// The oscillation watchdog: the verdict's limit-cycle detector (verdict.h)
// in causal form, for the 100 Hz loop of crane deploy (and its replay). It
// sees only past samples: the centre is the mean of the last kWindow_s; a
// half-cycle completes when the deviation from it crosses the hysteresis
// (half of kBand) on the other side; its peak is the largest deviation in
// it. It trips on the half-cycle that completes kHalfCycles in a row, each
// less than kMaxHalfPeriod_s after the last, every peak but the first (which
// may be cut) beyond kBand, whose trend (least squares of ln peak on time)
// does not decay: at least x kSustained per period. A swing the crane
// damps (a load impulse's ring, the path's end) decays and never trips; a
// limit cycle or a growing one does, about three periods after it starts.
// The bounds are fixed: a scenario cannot turn the watchdog off.
// Preallocated: Update allocates only on the cycle it trips (the message).
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace crane::metrics {

class OscillationWatchdog {
 public:
  static constexpr double kBand = 2e-3;            // [m]: the verdict's default band
  static constexpr double kWindow_s = 5.0;         // the centre's past span [s]: the verdict's window
  static constexpr int kHalfCycles = 6;            // three periods
  static constexpr double kMaxHalfPeriod_s = 5.0;  // [s]: slower is a drift, not a swing
  static constexpr double kSustained = 0.95;       // per period, as the verdict's limit cycle

  // `name` for the message ("tip z (from the cylinders)"); `period` of the samples [s].
  OscillationWatchdog(std::string name, double period)
      : name_(std::move(name)), past_(static_cast<size_t>(std::lround(kWindow_s / period))) {}

  // One sample at time t [s]; true on the sample it trips, `why` saying what it saw.
  bool Update(double t, double y, std::string& why) {
    // The centre: the mean of the window before this sample (a full one before judging).
    const bool full = count_ == past_.size();
    const double centre = count_ > 0 ? sum_ / static_cast<double>(count_) : y;
    if (full) sum_ -= past_[head_];
    past_[head_] = y;
    sum_ += y;
    head_ = (head_ + 1) % past_.size();
    count_ = std::min(count_ + 1, past_.size());
    if (!full) return false;
    const double e = y - centre;
    const int s = e > 0.5 * kBand ? 1 : (e < -0.5 * kBand ? -1 : 0);
    bool tripped = false;
    if (s != 0 && s != sign_) {
      if (sign_ != 0) {
        if (n_ > 0 && t - crossing_[(n_ - 1) % kRing] > kMaxHalfPeriod_s) n_ = 0;  // a pause: a new run of swings
        crossing_[n_ % kRing] = t;
        peak_[n_ % kRing] = peak_now_;
        ++n_;
        tripped = Judge(why);
      }
      sign_ = s;
      peak_now_ = 0.0;
    }
    peak_now_ = std::max(peak_now_, std::abs(e));
    return tripped;
  }

 private:
  static constexpr int kRing = 16;
  bool Judge(std::string& why) const {
    if (n_ < kHalfCycles) return false;
    double st = 0, sy = 0, stt = 0, sty = 0;
    const int m = kHalfCycles - 1;
    for (int k = n_ - m; k < n_; ++k) {  // the run's first half-cycle left out (it may be cut)
      const double peak = peak_[k % kRing];
      if (!(peak > kBand)) return false;
      const double tk = 0.5 * (crossing_[(k - 1) % kRing] + crossing_[k % kRing]), yk = std::log(peak);
      st += tk, sy += yk, stt += tk * tk, sty += tk * yk;
    }
    const double slope = (m * sty - st * sy) / (m * stt - st * st);  // [1/s]
    const double first = crossing_[(n_ - kHalfCycles) % kRing], last = crossing_[(n_ - 1) % kRing];
    const double period = 2.0 * (last - first) / (kHalfCycles - 1);
    const double ratio = std::exp(slope * period);
    if (!(ratio >= kSustained)) return false;
    const double amplitude = 0.5 * (peak_[(n_ - 1) % kRing] + peak_[(n_ - 2) % kRing]);
    why = fmt::format(
        "oscillation: {} swings +-{:.2f} mm with a period of {:.2f} s (x{:.2f} per period over {} half-cycles), "
        "beyond the {:.2f} mm band",
        name_, amplitude * 1e3, period, ratio, kHalfCycles, kBand * 1e3);
    return true;
  }

  std::string name_;
  std::vector<double> past_;
  size_t head_ = 0, count_ = 0;
  double sum_ = 0.0;
  int sign_ = 0, n_ = 0;
  double peak_now_ = 0.0;
  std::array<double, kRing> crossing_{}, peak_{};
};

}  // namespace crane::metrics
