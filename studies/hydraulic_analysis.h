// Measurements of the hydraulic crane that the model check reports and the
// tests bound: steady piston velocities at full command (the feedforward
// gains of Table 7) and the telescope's motion sequence (section 5).
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "sim/model.h"

namespace crane::studies {

// Table 7's feedforward gains as velocities at full command, 1/k_ff [m/s].
struct PaperVelocity {
  double out, in;
};
PaperVelocity PaperFeedforwardVelocity(int circuit);  // 0 main, 1 knuckle, 2 telescope

// Mean velocity [m/s] of circuit's position sensor between t_from and t_to [s]
// after the valve of `circuit` steps to command u at rest at x (held by
// HoldWithActuators, other valves closed), with the model's payload.
double SteadyVelocity(const mjModel* m, mjData* d, const sim::CraneModel& c, int circuit, double u,
                      const kinematics::CylinderPositions& x, double t_from = 1.0, double t_to = 3.0);

struct FeedforwardCheck {
  const char* name;      // "main", "knuckle", "telescope stages 1-2", ...
  int circuit;
  double command;        // +1 out-stroke, -1 in-stroke
  double model_m_s;      // measured |velocity|
  double paper_m_s;      // 1 / k_ff
  double error_pct;
};

// Main and knuckle both ways from the laboratory start; the telescope both
// ways with stages 1-2 moving and with stages 3-4 moving.
std::vector<FeedforwardCheck> MeasureFeedforward(const mjModel* m, mjData* d, const sim::CraneModel& c);

struct TelescopeMotion {
  std::array<double, 4> start_s;  // when each stage has moved 10 mm [s]; NaN if it never did
  std::array<double, 4> end_s;    // when it came within 10 mm of its far stop [s]; NaN if never
  std::array<int, 4> order;       // stage numbers (1-4) by start time
  // x_t's mean velocity over the full stroke [m/s] (NaN if it did not finish): the distance from
  // 10 mm past its start to 10 mm short of its far end over the time between. The one figure a
  // single k_ff can match for a cylinder whose stages move in sequence at different speeds.
  double stroke_mean_m_s = NAN;
};

// Full telescope command u (+1 out from retracted, -1 in from fully out) for
// up to t_max [s] at the laboratory start's main and knuckle positions.
TelescopeMotion MeasureTelescopeSequence(const mjModel* m, mjData* d, const sim::CraneModel& c, double u,
                                         double t_max = 45.0);

}  // namespace crane::studies
