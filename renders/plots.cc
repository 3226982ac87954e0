#include "renders/plots.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "core/number.h"
#include "renders/gl_context.h"
#include "studies/run_metrics.h"

namespace crane::renders {
namespace {

// A run's line style: its part's colour, dashed in the paper's configuration.
std::string Style(const PlotRun& r) {
  return fmt::format("lw 2 lc rgb '{}'{}", PartColour(r.part).Hex(), PaperConfiguration(r.name) ? " dt 2" : "");
}

// A run's CSV, columns 1 (time) and 12 (tip z), the header skipped.
void ReadTipZ(const std::string& csv, std::vector<double>& time, std::vector<double>& z) {
  std::ifstream f(csv);
  if (!f) throw RenderError(fmt::format("{}: cannot read the run's CSV for the deflection plot", csv));
  std::string line;
  std::getline(f, line);
  while (std::getline(f, line)) {
    // The fields as text, each read by the project's one number reader (core/number.h).
    std::vector<std::string_view> field;
    for (std::string_view rest = line;;) {
      const size_t comma = rest.find(',');
      field.push_back(rest.substr(0, comma));
      if (comma == std::string_view::npos || field.size() == 12) break;
      rest.remove_prefix(comma + 1);
    }
    const auto t = ParseNumber(field[0]);
    if (!t) throw RenderError(fmt::format("{}: a row without a time: {}", csv, line.substr(0, 40)));
    const auto v = field.size() == 12 ? ParseNumber(field[11]) : std::nullopt;
    if (!v) throw RenderError(fmt::format("{}: a row without tip z (column 12)", csv));
    time.push_back(*t);
    z.push_back(*v);
  }
}

}  // namespace

std::vector<PlotRun> PlotRunsOf(const nlohmann::ordered_json& summary) {
  std::vector<PlotRun> runs;
  std::map<std::string, int> uses;
  for (const auto& r : summary.at("runs")) {
    PlotRun p;
    p.name = r.at("name").get<std::string>();
    p.csv = r.value("csv", std::string());
    p.part = PartOf(r.at("payload_kg").get<double>(), r.value("static_compensation", false),
                    r.value("dynamic_compensation", false));
    p.label = RunLabel(p.part, p.name);
    const auto& m = r.value("motion_max_z_mm", nlohmann::ordered_json());
    p.motion_max_z_mm = m.is_number() ? m.get<double>() : NAN;
    ++uses[p.label];
    runs.push_back(std::move(p));
  }
  for (auto& p : runs)
    if (uses[p.label] > 1) p.label += " (" + p.name + ")";
  return runs;
}

MotionWindow MotionWindowOf(const nlohmann::ordered_json& summary) {
  if (!summary.contains("motion")) return kNoWindow;
  const auto& w = summary["motion"]["window_s"];
  return {w[0].get<double>(), w[1].get<double>()};
}

std::string RunLines(const std::vector<PlotRun>& runs, const std::string& using_expr) {
  std::string s;
  for (size_t i = 0; i < runs.size(); ++i) {
    s += fmt::format("{}'{}' using {} with lines {} title '{}'", i ? ", " : "", Quoted(runs[i].csv), using_expr,
                     Style(runs[i]), Quoted(runs[i].label));
  }
  return s;
}

std::vector<std::string> WritePlots(const std::string& experiment, const std::vector<PlotRun>& runs,
                                    const std::string& out_dir, const MotionWindow& window, int width, int height) {
  RequireGnuplot();
  if (runs.empty()) throw RenderError("no runs to plot");
  const std::string head = fmt::format(
      "set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset datafile separator ','\nset grid\n"
      "set key outside right\n",
      width, height);
  std::vector<std::string> out;
  auto png = [&](const std::string& what) { return fmt::format("{}/{}_{}.png", out_dir, experiment, what); };

  // Figures 23, 27, 29: tip z against time.
  out.push_back(png("tip_z"));
  Gnuplot(head + fmt::format("set title '{}: vertical tip position'\nset xlabel 'time [s]'\nset ylabel 'tip z [m]'\n"
                             "plot {}\n",
                             Quoted(experiment), RunLines(runs, "1:12")),
          out.back());
  // Figure 26: the tip's path in the xz-plane.
  out.push_back(png("tip_path"));
  Gnuplot(head + fmt::format("set title '{}: tip path'\nset xlabel 'tip x [m]'\nset ylabel 'tip z [m]'\n"
                             "plot {}\n",
                             Quoted(experiment), RunLines(runs, "11:12")),
          out.back());
  // Figures 24, 28: the compensators' contributions, for the compensated run (the last compensated one
  // of ours: the paper's configuration comes after it).
  const PlotRun* c = &runs.back();
  for (const auto& r : runs)
    if (r.part == Part::kCompensated && !PaperConfiguration(r.name)) c = &r;
  out.push_back(png("compensation"));
  Gnuplot(fmt::format("set terminal pngcairo size {},{} font 'sans,12'\nset datafile separator ','\nset grid\n"
                      "set key outside right\n"
                      "set multiplot layout 2,1 title '{}: the {} run'\n"
                      "set ylabel '{{/Symbol D}}x_{{ref}} [mm]'\nset xlabel 'time [s]'\n"
                      "plot '{}' using 1:(1000*($5-$2)) with lines lw 2 title 'main', "
                      "'{}' using 1:(1000*($6-$3)) with lines lw 2 title 'knuckle'\n"
                      "set ylabel 'main valve command [-]'\n"
                      "plot '{}' using 1:25 with lines lw 2 title 'u_{{comp}}', "
                      "'{}' using 1:($19+$22) with lines lw 2 title 'u_{{FF}} + u_{{FB}}'\n"
                      "unset multiplot\n",
                      width, height, Quoted(experiment), Quoted(c->label), Quoted(c->csv), Quoted(c->csv),
                      Quoted(c->csv), Quoted(c->csv)),
          out.back());
  out.push_back(WriteDeflectionPlot(experiment, runs, out_dir, window, width, height));
  return out;
}

std::string WriteDeflectionPlot(const std::string& experiment, const std::vector<PlotRun>& runs,
                                const std::string& out_dir, const MotionWindow& window, int width, int height) {
  RequireGnuplot();
  const std::string script = DeflectionScript(experiment, runs, window, width, height);
  const std::string png = fmt::format("{}/{}_deflection.png", out_dir, experiment);
  Gnuplot(script, png);
  return png;
}

std::string DeflectionScript(const std::string& experiment, const std::vector<PlotRun>& runs,
                             const MotionWindow& window, int width, int height) {
  if (runs.empty()) throw RenderError("no runs for the deflection plot");
  std::vector<std::vector<double>> time(runs.size()), z(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) ReadTipZ(runs[i].csv, time[i], z[i]);
  // Each run against its own configuration's unloaded run: the last reference before it in the list
  // (the first one if none is before it). The paper's configuration rests 7.9 mm below ours unloaded.
  auto reference_of = [&](size_t i) {
    int r = -1;
    for (size_t k = 0; k < runs.size(); ++k) {
      if (!runs[k].reference()) continue;
      if (k < i || r < 0) r = static_cast<int>(k);
      if (k >= i) break;
    }
    return r;
  };
  if (reference_of(0) < 0 && z[0].empty()) throw RenderError(fmt::format("{}: no rows", runs[0].csv));
  std::string data, plot;
  std::set<int> used;
  std::vector<std::pair<std::string, int>> titles;  // each drawn run's key entry, less its end, and its reference
  for (size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].reference()) continue;
    const int r = reference_of(i);
    if (r >= 0) used.insert(r);
    // Row by row against the reference run (the same 100 Hz grid), as far as both go.
    const size_t n = r < 0 ? z[i].size() : std::min(z[i].size(), z[r].size());
    data += fmt::format("$run{} << EOD\n", i);
    double last = NAN;
    for (size_t k = 0; k < n; ++k) {
      if (r >= 0 && std::abs(time[i][k] - time[r][k]) > 1e-6) {
        throw RenderError(fmt::format("{} and {}: the rows' times differ at row {} ({} s, {} s)", runs[i].csv,
                                      runs[r].csv, k + 2, time[i][k], time[r][k]));
      }
      last = 1000.0 * (z[i][k] - (r < 0 ? z[0][0] : z[r][k]));
      data += fmt::format("{:.17g} {:.17g}\n", time[i][k], last);
    }
    data += "EOD\n";
    // The label is the summary's metric: the mean over the settling window (studies/run_metrics.h).
    const double settled = 1000.0 * (metrics::FinalValue(time[i], z[i], studies::kSettleWindow) -
                                     (r < 0 ? z[0][0] : metrics::FinalValue(time[r], z[r], studies::kSettleWindow)));
    const std::string motion = std::isfinite(runs[i].motion_max_z_mm)
                                   ? fmt::format("; motion max |dz| {:.1f} mm", runs[i].motion_max_z_mm)
                                   : std::string();
    // dz, signed (tip z minus the reference); the deflection, metrics/deflection.h's sign, is -dz.
    titles.push_back({fmt::format("{}$run{} using 1:2 with lines {} title '{} (dz {:+.2f} mm, mean of the last "
                                  "{:g} s{}",
                                  titles.empty() ? "" : ", ", i, Style(runs[i]), Quoted(runs[i].label),
                                  std::isfinite(settled) ? settled : last, studies::kSettleWindow, motion),
                      r});
  }
  // Each run's reference in its key only when there are several (the title names a single one): a
  // key too wide for the plot is dropped by gnuplot.
  for (const auto& [title, r] : titles) {
    plot += title + (used.size() > 1 && r >= 0 ? "; vs " + Quoted(runs[r].label) : "") + ")'";
  }
  std::string reference;
  for (int r : used) reference += (reference.empty() ? "the " : " or the ") + runs[r].label;
  reference = used.empty() ? fmt::format("the {} tip z at t = 0", runs[0].label) : reference + " run's tip z";
  // The motion's window, where its metrics are measured (studies::MotionWindow), shaded.
  const std::string shade =
      std::isfinite(window.first) && window.second > window.first
          ? fmt::format(
                "set object 1 rect from {:.3f}, graph 0 to {:.3f}, graph 1 fc rgb '#ececec' fs solid noborder behind\n"
                "set label 1 'motion window {:.1f}-{:.1f} s' at {:.3f}, graph 0.96 offset 0.5,0\n",
                window.first, window.second, window.first, window.second, window.first)
          : std::string();
  return fmt::format(
      "set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\nset key below font 'sans,10'\n{}{}"
      "set title '{}: dz, the tip z minus {} (the deflection is -dz)'\nset xlabel 'time [s]'\n"
      "set ylabel 'dz = tip z - reference [mm]'\nplot {}, 0 with lines lw 1 lc rgb '#222222' notitle\n",
      width, height, shade, data, Quoted(experiment), Quoted(reference), plot);
}

}  // namespace crane::renders
