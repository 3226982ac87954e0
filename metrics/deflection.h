// The deflection's one sign and its two metrics.
//
// Sign: a deflection is how far the payload puts the tip below (z) and inside
// (x, toward the slewing column) the unloaded tip, in mm: positive when the tip
// sinks, as the paper's 56.8 mm. Every reported deflection uses
// DeflectionMm: crane model-check's, the experiments' and batches' summaries,
// the deflection plot and its labels. (The controller's estimate
// ControllerOutput::delta is another quantity: the tip's displacement vector,
// loaded minus unloaded, in m, that the compensator subtracts.)
//
// Two metrics, two names:
//   equilibrium deflection: crane model-check's, the static solve
//     (sim::StaticDeflection): the tip at equilibrium with and without the
//     payload, the cylinders held, nothing simulated;
//   static deflection: the experiments' and batches' (static_deflection_mm),
//     the lockstep runs': the mean of the last kSettleWindow s of a run's tip
//     against the unloaded reference run's (studies::CompareStatic).
#pragma once

#include <vector>

namespace crane::metrics {

// The deflection [mm] of a tip coordinate `loaded` against the unloaded tip's `unloaded` [m].
inline double DeflectionMm(double loaded, double unloaded) { return (unloaded - loaded) * 1000.0; }

// The mean of z over the last `window` of t [s]: a run's final value (NaN for an empty run).
double FinalValue(const std::vector<double>& t, const std::vector<double>& z, double window);

}  // namespace crane::metrics
