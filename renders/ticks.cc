#include "renders/ticks.h"

#include <algorithm>
#include <cmath>

namespace crane::renders {

int Ticks::Intervals() const { return static_cast<int>(std::lround((hi - lo) / step)); }

int Ticks::Decimals() const { return std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9))); }

Ticks RoundTicks(double lo, double hi, int max_intervals, double min_step) {
  max_intervals = std::max(1, max_intervals);
  if (!(hi > lo)) {  // one value (or none): a range about it
    const double half = lo != 0.0 && std::isfinite(lo) ? 0.1 * std::abs(lo) : 1.0;
    if (!std::isfinite(lo)) lo = 0.0;
    hi = lo + half, lo -= half;
  }
  // From the decade below span / max_intervals upwards: 1, 2, 5, 10, 20, ...
  double decade = std::pow(10.0, std::floor(std::log10((hi - lo) / max_intervals)));
  for (;; decade *= 10.0) {
    for (const double m : {1.0, 2.0, 5.0}) {
      const double step = m * decade;
      if (step < min_step) continue;
      // A bound already on a tick stays there (the 1e-9: a float's last bit).
      const double a = std::floor(lo / step + 1e-9) * step, b = std::ceil(hi / step - 1e-9) * step;
      if (std::lround((b - a) / step) <= max_intervals) return {a == 0.0 ? 0.0 : a, b == 0.0 ? 0.0 : b, step};
    }
  }
}

Ticks FigureYTicks(double lo, double hi, int max_intervals) {
  Ticks t = RoundTicks(lo, hi, max_intervals);
  for (int i = 0; i < 8; ++i) {  // a wider range, a coarser step: two rounds at most in practice
    const double unit = std::pow(10.0, std::floor(std::log10(t.hi - t.lo) + 1e-9));
    const double a = std::floor(t.lo / unit + 1e-9) * unit, b = std::ceil(t.hi / unit - 1e-9) * unit;
    if (std::abs(a - t.lo) < 1e-9 * unit && std::abs(b - t.hi) < 1e-9 * unit) break;
    t = RoundTicks(a, b, max_intervals);
  }
  return t;
}

}  // namespace crane::renders
