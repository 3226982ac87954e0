#include "metrics/verdict.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace crane::metrics {
namespace {

// The peaks' trend per period that counts as sustained (a decay slower than this is zeta
// below 0.008: a swing that will not settle in any run) and as growing.
constexpr double kSustained = 0.95, kGrowing = 1.05;

constexpr const char* kNames[] = {"settled", "limit_cycle", "diverged", "not_settled", "faulted"};

// How bad a verdict is, to pick the worst signal's.
int Rank(Verdict v) {
  switch (v) {
    case Verdict::kSettled: return 0;
    case Verdict::kNotSettled: return 1;
    case Verdict::kLimitCycle: return 2;
    case Verdict::kDiverged: return 3;
    case Verdict::kFaulted: return 4;
  }
  return 4;
}

RunVerdict JudgeOne(const std::vector<double>& t, const std::vector<double>& y, const std::string& name,
                    double quiet_from, const VerdictCriteria& c) {
  RunVerdict v;
  const double end = t.back();
  if (end - quiet_from < c.window - 1e-9) {
    v.reason = fmt::format("the run ends {:.2f} s after its last event (t = {:.2f} s), less than the {:.2f} s window",
                           std::max(0.0, end - quiet_from), quiet_from, c.window);
    return v;
  }
  // The mean and the largest deviation from it over the last window.
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= end - c.window - 1e-9) sum += y[i], ++n;
  const double mean = sum / n;
  double dev = 0.0;
  for (size_t i = 0; i < t.size(); ++i)
    if (t[i] >= end - c.window - 1e-9) dev = std::max(dev, std::abs(y[i] - mean));
  if (!std::isfinite(dev)) {
    v.verdict = Verdict::kDiverged;
    v.reason = fmt::format("{} is not finite in the last {:.2f} s", name, c.window);
    return v;
  }
  if (dev <= c.band) {
    v.verdict = Verdict::kSettled;
    v.reason = fmt::format("{} within {:.2f} mm of its mean over the last {:.2f} s (band {:.2f} mm)", name,
                           dev * 1e3, c.window, c.band * 1e3);
    return v;
  }
  // Half-cycles about the final mean over the quiet span: a sign change counts once the
  // deviation has crossed the hysteresis on the other side. First with half the last window's
  // largest deviation (the dominant swing, not a ripple riding on it), and, if that finds fewer
  // than four, with half the band (a swing that grew into the window, or a small one).
  std::vector<double> crossings, peaks;  // crossing times; peak |deviation| of each completed half-cycle
  auto half_cycles = [&](double hysteresis) {
    crossings.clear();
    peaks.clear();
    int sign = 0;
    double peak = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
      if (t[i] < quiet_from) continue;
      const double e = y[i] - mean;
      const int s = e > hysteresis ? 1 : (e < -hysteresis ? -1 : 0);
      if (s != 0 && s != sign) {
        if (sign != 0) crossings.push_back(t[i]), peaks.push_back(peak);
        sign = s;
        peak = 0.0;
      }
      peak = std::max(peak, std::abs(e));
    }
  };
  half_cycles(std::max(0.5 * c.band, 0.5 * dev));
  if (peaks.size() < 4) half_cycles(0.5 * c.band);
  const size_t h = peaks.size();  // completed half-cycles; peaks[0] may be cut by quiet_from
  if (h >= 4) {
    // The trend of the peaks over the quiet span (ln peak against time, least squares, the
    // first half-cycle left out), per period: a decay, a sustained swing or a growth.
    double st = 0, sy = 0, stt = 0, sty = 0;
    const double m = static_cast<double>(h - 1);
    for (size_t k = 1; k < h; ++k) {
      const double tk = 0.5 * (crossings[k - 1] + crossings[k]), yk = std::log(peaks[k]);
      st += tk, sy += yk, stt += tk * tk, sty += tk * yk;
    }
    const double slope = (m * sty - st * sy) / (m * stt - st * st);  // [1/s]
    // Over whole periods (an even number of crossing intervals): about a centre that is not the
    // swing's, successive half-cycles are unequal, but each pair adds up to a period.
    const size_t first = (h - 1) % 2;
    v.period = 2.0 * (crossings[h - 1] - crossings[first]) / static_cast<double>(h - 1 - first);
    v.amplitude = 0.5 * (peaks[h - 1] + peaks[h - 2]);
    const double ratio = std::exp(slope * v.period);
    if (ratio > kGrowing) {
      v.verdict = Verdict::kDiverged;
      v.reason = fmt::format("{} oscillates with a growing amplitude ({:.2f} mm, x{:.2f} per period of {:.2f} s)", name,
                             v.amplitude * 1e3, ratio, v.period);
      return v;
    }
    if (ratio >= kSustained) {
      v.verdict = Verdict::kLimitCycle;
      v.reason = fmt::format(
          "{} swings +-{:.2f} mm with a period of {:.2f} s (x{:.2f} per period over {} half-cycles), "
          "beyond the {:.2f} mm band",
          name, v.amplitude * 1e3, v.period, ratio, h, c.band * 1e3);
      return v;
    }
    v.reason = fmt::format(
        "{} still decays at the end (x{:.2f} per period of {:.2f} s; {:.2f} mm off its mean in the last {:.2f} s)",
        name, ratio, v.period, dev * 1e3, c.window);
    v.amplitude = v.period = NAN;
    return v;
  }
  v.reason = fmt::format("{} moves {:.2f} mm from its mean in the last {:.2f} s without a sustained oscillation "
                         "(a drift or a slow decay)", name, dev * 1e3, c.window);
  return v;
}

}  // namespace

const char* VerdictName(Verdict v) { return kNames[static_cast<int>(v)]; }

bool ParseVerdict(const std::string& name, Verdict& out) {
  for (int i = 0; i < 5; ++i)
    if (name == kNames[i]) return out = static_cast<Verdict>(i), true;
  return false;
}

RunVerdict Judge(const std::vector<double>& t, const std::vector<JudgedSignal>& signals, double quiet_from,
                 const VerdictCriteria& criteria) {
  if (t.empty()) return Failed(Verdict::kNotSettled, "the run has no samples");
  RunVerdict worst;
  bool first = true;
  std::vector<std::string> settled;
  for (const auto& s : signals) {
    RunVerdict v = JudgeOne(t, *s.y, s.name, quiet_from, criteria);
    if (v.verdict == Verdict::kSettled) settled.push_back(v.reason);
    if (first || Rank(v.verdict) > Rank(worst.verdict)) worst = v, first = false;
  }
  if (worst.verdict == Verdict::kSettled && settled.size() > 1) {
    worst.reason.clear();
    for (size_t i = 0; i < settled.size(); ++i) worst.reason += (i ? "; " : "") + settled[i];
  }
  return worst;
}

RunVerdict Failed(Verdict v, const std::string& reason) {
  RunVerdict r;
  r.verdict = v;
  r.reason = reason;
  return r;
}

}  // namespace crane::metrics
