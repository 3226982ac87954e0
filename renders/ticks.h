// Round axis ticks: a step of 1, 2 or 5 x 10^n and a range that starts and
// ends on a tick, for the live plot of the video (mjr_figure spaces its
// grid evenly over the range it is given) and the PNGs' counts.
#pragma once

namespace crane::renders {

struct Ticks {
  double lo = 0.0, hi = 1.0, step = 1.0;  // lo and hi are whole multiples of step
  int Intervals() const;                  // (hi - lo) / step
  int Decimals() const;                   // the decimals a tick label needs: 0 for 5, 1 for 0.2
};

// The smallest round step with at most `max_intervals` intervals over [lo, hi], at least
// `min_step` (1 for counts: whole-number ticks). An empty range (lo >= hi) is widened about lo.
Ticks RoundTicks(double lo, double hi, int max_intervals = 5, double min_step = 0.0);

// The same for the y axis of MuJoCo's mjr_figure, which widens a y range to whole multiples of the
// power of ten below its span (3.17: [-150, 50] is drawn as [-200, 100]): round ticks on a range it
// leaves as it is, so that its evenly spaced grid lines fall on them.
Ticks FigureYTicks(double lo, double hi, int max_intervals = 4);

}  // namespace crane::renders
