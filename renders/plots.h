// PNG plots of an experiment in the manner of the paper's figures, drawn by
// gnuplot from the runs' CSVs: tip z against time (Figures 23, 27, 29), the
// tip's path in the xz-plane (Figure 26), and what the compensators did
// (Figures 24, 28: change of the cylinder references, u_comp beside u_ff + u_fb).
#pragma once

#include <string>
#include <vector>

namespace crane::renders {

struct PlotRun {
  std::string name, csv;  // a run of studies::RunLockstep's CSV format
};

// Writes <out_dir>/<experiment>_<plot>.png (each atomically) and returns
// their paths. Throws RenderError if gnuplot is missing or fails.
std::vector<std::string> WritePlots(const std::string& experiment, const std::vector<PlotRun>& runs,
                                    const std::string& out_dir, int width = 1000, int height = 600);

bool GnuplotAvailable();

}  // namespace crane::renders
