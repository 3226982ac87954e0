#include "renders/palette.h"

#include <cmath>
#include <fmt/format.h>

namespace crane::renders {

std::string Colour::Hex() const {
  auto byte = [](float c) { return static_cast<int>(std::lround(255.0f * c)); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(r), byte(g), byte(b));
}

const char* PartName(Part p) {
  switch (p) {
    case Part::kUnloaded: return "unloaded";
    case Part::kUncompensated: return "uncompensated";
    case Part::kCompensated: return "compensated";
  }
  return "?";
}

// Hues nothing else in the scene has (the crane is brown, tan and grey, the
// background black), deep enough to read on the PNGs' white: green, cyan,
// magenta, 120 degrees apart.
Colour PartColour(Part p) {
  switch (p) {
    case Part::kUnloaded: return {0.13f, 0.69f, 0.25f, "green"};     // #21b040
    case Part::kUncompensated: return {0.0f, 0.66f, 0.78f, "cyan"};   // #00a8c7
    case Part::kCompensated: return {0.82f, 0.13f, 0.82f, "magenta"};  // #d121d1
  }
  return kStartColour;
}

Part PartOf(double payload_kg, bool static_compensation, bool dynamic_compensation) {
  if (payload_kg == 0.0) return Part::kUnloaded;
  return static_compensation || dynamic_compensation ? Part::kCompensated : Part::kUncompensated;
}

bool PaperConfiguration(const std::string& run_name) { return run_name.ends_with("-paper"); }

std::string RunLabel(Part p, const std::string& run_name) {
  return std::string(PartName(p)) + (PaperConfiguration(run_name) ? " (paper)" : "");
}

}  // namespace crane::renders
