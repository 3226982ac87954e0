// A run's verdict from documented criteria (docs/scenario.md, "Verdicts"):
// what an engineer needs before any figure, because a mean over the last
// seconds hides a crane that swings about it.
//   settled      every judged signal stays within `band` of its mean over the last `window`;
//   limit_cycle  it does not, and oscillates about it with an amplitude that holds: over the
//                quiet span at least four half-cycles (crossings with a hysteresis of half the
//                last window's largest deviation, or of half the band if that finds fewer), whose peaks' trend
//                (least squares of ln peak on time, the first left out) is within x0.95-x1.05
//                per period;
//   diverged     the oscillation grows (above x1.05 per period), or the plant
//                failed (a MuJoCo warning, a non-finite reading, a cylinder past its stop);
//   not_settled  the run ended before the criteria could be met: its quiet span (after the
//                path and the last impulse) is shorter than the window, or the signal still
//                decays or drifts at the end;
//   faulted      the crane interface faulted (a bus timeout, a watchdog, a refused start).
// No MuJoCo: `crane deploy` judges its runs with the same code.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace crane::metrics {

enum class Verdict { kSettled, kLimitCycle, kDiverged, kNotSettled, kFaulted };
const char* VerdictName(Verdict v);  // "settled", "limit_cycle", ...
// The verdict of a name as VerdictName writes it; false for another word.
bool ParseVerdict(const std::string& name, Verdict& out);

// The criteria: a scenario's verdict.band and verdict.window, whose defaults are the schema's
// (scenario::VerdictSpec); plain numbers here, so that metrics/ needs no scenario.
struct VerdictCriteria {
  double band;    // half-width about the final mean [m]; also the settling time's band
  double window;  // the last seconds judged, and the window of every final value [s]
};

struct RunVerdict {
  Verdict verdict = Verdict::kNotSettled;
  std::string reason;      // a sentence with the figures it rests on
  double amplitude = NAN;  // limit_cycle / diverged: half the last period's peak-to-peak [m]
  double period = NAN;     // limit_cycle / diverged: [s]
  bool ok() const { return verdict == Verdict::kSettled; }
};

struct JudgedSignal {
  std::string name;             // "tip z", for the reason
  const std::vector<double>* y;  // the same length as the time
};

// Judges `signals` (sampled at `t`) over [quiet_from, end]; the worst signal's verdict wins
// (diverged, limit_cycle, not_settled, settled).
RunVerdict Judge(const std::vector<double>& t, const std::vector<JudgedSignal>& signals, double quiet_from,
                 const VerdictCriteria& criteria);

// A run that stopped early: `faulted` (the interface) or `diverged` (the plant).
RunVerdict Failed(Verdict v, const std::string& reason);

}  // namespace crane::metrics
