// The one palette: each run of a comparison has one name and one colour,
// the same in the video (markers, trails, labels, live plot) and in every
// PNG (gnuplot's `lc rgb`). A run's part is read from its spec (payload,
// compensators), not from its file name; the runs are named so too
// (studies::RunPartName, Palette.TheRunsNamesAreTheirParts).
#pragma once

#include <string>

namespace crane::renders {

enum class Part { kUnloaded, kUncompensated, kCompensated };

struct Colour {
  float r, g, b;     // [0, 1]
  const char* name;  // as the video's labels say it
  std::string Hex() const;  // "#rrggbb", gnuplot's form
};

// "unloaded", "uncompensated", "compensated".
const char* PartName(Part p);
Colour PartColour(Part p);
// The colour of the reference marker when there is no unloaded run (impulse: where the solid tip
// starts): neutral grey, so that green always means the unloaded run.
inline constexpr Colour kStartColour{0.75f, 0.75f, 0.75f, "grey"};

// No payload: unloaded (the reference); a compensator on: compensated; else uncompensated.
Part PartOf(double payload_kg, bool static_compensation, bool dynamic_compensation);

// A run's label where a user reads it: the part's name, with " (paper)" for the paper's
// configuration (a run whose name ends in "-paper", studies/paper_experiments.cc).
std::string RunLabel(Part p, const std::string& run_name);
bool PaperConfiguration(const std::string& run_name);

}  // namespace crane::renders
