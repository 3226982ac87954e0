// PNG plots of an experiment in the manner of the paper's figures, drawn by
// gnuplot (renders/gnuplot.h) from the runs' CSVs: tip z against time (Figures 23, 27, 29), the
// tip's path in the xz-plane (Figure 26), and what the compensators did
// (Figures 24, 28: change of the cylinder references, u_comp beside u_ff + u_fb),
// the deflection in mm against time (each run's tip z minus the reference's:
// the figure that shows the reduction); and a batch's metrics as histograms
// and against the sweep's keys. Each run is drawn in its part's colour and
// named by it (renders/palette.h); the paper's configuration dashed.
#pragma once

#include <nlohmann/json.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "renders/gnuplot.h"
#include "renders/palette.h"

namespace crane::renders {

struct PlotRun {
  std::string name, csv;  // the run's own name (its CSV's); a run of studies::RunLockstep's CSV format
  // Unloaded: the runs after it (up to the next unloaded run) are plotted as their tip z minus
  // its, row by row; each configuration its own.
  Part part = Part::kUncompensated;
  std::string label;  // where a user reads it: RunLabel
  // Its largest |tip z - the reference's| during the motion (the summary's motion metric) [mm];
  // NaN: none to show.
  double motion_max_z_mm = NAN;
  bool reference() const { return part == Part::kUnloaded; }
};
// The runs of an experiment's summary (its `runs`: name, csv, payload_kg, the compensators,
// motion_max_z_mm), each with its part and label; two runs that would share a label get their
// names added.
std::vector<PlotRun> PlotRunsOf(const nlohmann::ordered_json& summary);

// The motion's window [s] (studies::MotionWindow), shaded in the deflection plot; NaN: none.
using MotionWindow = std::pair<double, double>;
inline const MotionWindow kNoWindow{NAN, NAN};
// The summary's `motion.window_s`, or kNoWindow.
MotionWindow MotionWindowOf(const nlohmann::ordered_json& summary);

// Writes <out_dir>/<experiment>_<plot>.png (each atomically: tip_z, tip_path,
// compensation, deflection) and returns their paths. Throws RenderError if
// gnuplot is missing or fails or warns, or a CSV cannot be read.
std::vector<std::string> WritePlots(const std::string& experiment, const std::vector<PlotRun>& runs,
                                    const std::string& out_dir, const MotionWindow& window = kNoWindow,
                                    int width = 1000, int height = 600);

// <out_dir>/<experiment>_deflection.png (atomically), which it returns: each
// run's tip z minus the reference in mm against time, the reference run's
// tip z row by row (the unloaded run, not drawn itself) or, without
// one, the first run's tip z at its first row (impulse: where it rests). The
// key has each run's mean dz over the settling window. Throws RenderError as WritePlots.
std::string WriteDeflectionPlot(const std::string& experiment, const std::vector<PlotRun>& runs,
                                const std::string& out_dir, const MotionWindow& window = kNoWindow,
                                int width = 1000, int height = 600);
// Its gnuplot script (without `set output`), for tests of what it draws.
std::string DeflectionScript(const std::string& experiment, const std::vector<PlotRun>& runs,
                             const MotionWindow& window = kNoWindow, int width = 1000, int height = 600);
// The tip z (columns "1:12") or tip path ("11:12") lines: each run in its part's colour and label.
std::string RunLines(const std::vector<PlotRun>& runs, const std::string& using_expr);

// What a batch's plotting wrote, and a line for each metric it did not draw (a constant metric:
// "simulated_s is 40 in all 16 cases: no distribution_simulated_s.png").
struct PlotSet {
  std::vector<std::string> written, not_drawn;
};

// A batch's distributions: per metric (a name and its values, studies::MetricValues)
// <out_dir>/distribution_<metric>.png, a histogram (Sturges' bins, whole-number count ticks)
// with the 5th percentile, the median and the 95th percentile (studies::Describe) marked;
// each written atomically. Throws RenderError as WritePlots.
// One metric's histogram script (without `set output`), for tests of what it draws.
std::string HistogramScript(const std::string& sweep, const std::string& metric, const std::vector<double>& values,
                            int width = 800, int height = 500);
PlotSet WriteDistributionPlots(const std::string& sweep,
                               const std::vector<std::pair<std::string, std::vector<double>>>& metrics,
                               const std::string& out_dir, int width = 800, int height = 500);

// A sweep's figures over its varied keys, from summary.json's rows (their `varied` and metrics): for
// one key, <out_dir>/sweep_<metric>.png draws each numeric metric against the key's values (a line
// through the cases in the key's order); for two keys that form a full grid (a product), a heatmap
// with each cell's value written in. A key whose values are not all numbers is placed in the order
// written, its values as tic labels. Nothing for other sweeps: more keys, or two
// that are not a grid (a zip, random draws). Each written atomically; throws RenderError as WritePlots.
PlotSet WriteSweepPlots(const std::string& sweep, const nlohmann::ordered_json& rows, const std::string& out_dir,
                        int width = 800, int height = 500);

// A metric's axis label with its unit, read from the name's suffix (the metrics' one naming rule,
// studies/row_metrics.h): "static_deflection_mm" -> "static_deflection_mm [mm]",
// "damping_ratio" -> "damping_ratio [-]".
std::string MetricAxisLabel(const std::string& metric);
// A sweep key's axis label with the unit the scenario's key table gives it (scenario/keys.h):
// "payload" -> "payload [kg]"; a key without a unit (or not in the table) as it is.
std::string KeyAxisLabel(const std::string& key);

// The decimals that show `values` to 4 significant digits of the largest |value| (a table's
// column or a plot's key: 23.13, not 23.1258), at most 9.
int DecimalsFor(const std::vector<double>& values);

// crane stability's plot from its CSV (apps/stability_cmd.cc): the largest
// stable k_pL against x_t, the shipped k_pL as a line, and the nonlinear runs
// at below x and above x the margin marked by whether they decayed or grew.
// Written atomically to `png`, which it returns. Throws RenderError as WritePlots.
std::string WriteStabilityPlot(const std::string& csv, double shipped_k_pl, double below, double above,
                               const std::string& png, int width = 900, int height = 650);

}  // namespace crane::renders
