#include "renders/plots.h"

#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <string_view>
#include <vector>

#include "core/number.h"
#include "renders/gl_context.h"
#include "studies/run_metrics.h"
#include "studies/statistics.h"

namespace crane::renders {
namespace {

// CSV columns (sim/experiment.cc): 1 time, 2-4 ref, 5-7 modified ref,
// 8-10 x, 11 tip x, 12 tip z, 19-21 u_ff, 22-24 u_fb, 25 u_comp.
std::string Lines(const std::vector<PlotRun>& runs, const std::string& using_expr) {
  std::string s;
  for (size_t i = 0; i < runs.size(); ++i) {
    s += fmt::format("{}'{}' using {} with lines lw 2 title '{}'", i ? ", " : "", runs[i].csv, using_expr, runs[i].name);
  }
  return s;
}

// A gnuplot single-quoted string's text: a quote is doubled.
std::string Quoted(std::string s) {
  for (size_t i = s.find('\''); i != std::string::npos; i = s.find('\'', i + 2)) s.insert(i, 1, '\'');
  return s;
}

void Gnuplot(const std::string& script, const std::string& png) {
  const std::string tmp = png + ".tmp";
  // Whatever gnuplot says goes to stderr: stdout is the subcommand's (its --json).
  std::FILE* p = popen("gnuplot 1>&2", "w");
  if (!p) throw RenderError("cannot start gnuplot");
  std::fputs(fmt::format("set output '{}'\n", tmp).c_str(), p);
  std::fputs(script.c_str(), p);
  std::fputs("\nunset output\n", p);
  const int status = pclose(p);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || std::rename(tmp.c_str(), png.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw RenderError(fmt::format("gnuplot failed drawing {}", png));
  }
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

bool GnuplotAvailable() { return std::system("command -v gnuplot > /dev/null 2>&1") == 0; }

namespace {
void RequireGnuplot() {
  if (!GnuplotAvailable()) throw RenderError("gnuplot is not installed (apt-get install gnuplot-nox, or scripts/setup.sh)");
}
}  // namespace

std::vector<std::string> WritePlots(const std::string& experiment, const std::vector<PlotRun>& runs,
                                    const std::string& out_dir, const MotionWindow& window, int width, int height) {
  RequireGnuplot();
  const std::string head = fmt::format(
      "set terminal pngcairo size {},{} font 'sans,12'\nset datafile separator ','\nset grid\nset key outside right\n",
      width, height);
  std::vector<std::string> out;
  auto png = [&](const std::string& what) { return fmt::format("{}/{}_{}.png", out_dir, experiment, what); };

  // Figures 23, 27, 29: tip z against time.
  out.push_back(png("tip_z"));
  Gnuplot(head + fmt::format("set title '{}: vertical tip position'\nset xlabel 'time [s]'\nset ylabel 'z_{{tip}} [m]'\n"
                             "plot {}\n",
                             experiment, Lines(runs, "1:12")),
          out.back());
  // Figure 26: the tip's path in the xz-plane.
  out.push_back(png("tip_path"));
  Gnuplot(head + fmt::format("set title '{}: tip path'\nset xlabel 'x_{{tip}} [m]'\nset ylabel 'z_{{tip}} [m]'\n"
                             "plot {}\n",
                             experiment, Lines(runs, "11:12")),
          out.back());
  // Figures 24, 28: the compensators' contributions, for the last run (the compensated one).
  const PlotRun& c = runs.back();
  out.push_back(png("compensation"));
  Gnuplot(head + fmt::format(
                     "set multiplot layout 2,1 title '{}: {} run'\n"
                     "set ylabel '{{/Symbol D}}x_{{ref}} [mm]'\nset xlabel 'time [s]'\n"
                     "plot '{}' using 1:(1000*($5-$2)) with lines lw 2 title 'main', "
                     "'{}' using 1:(1000*($6-$3)) with lines lw 2 title 'knuckle'\n"
                     "set ylabel 'main valve command [-]'\n"
                     "plot '{}' using 1:25 with lines lw 2 title 'u_{{comp}}', "
                     "'{}' using 1:($19+$22) with lines lw 2 title 'u_{{FF}} + u_{{FB}}'\n"
                     "unset multiplot\n",
                     experiment, c.name, c.csv, c.csv, c.csv, c.csv),
          out.back());
  out.push_back(WriteDeflectionPlot(experiment, runs, out_dir, window, width, height));
  return out;
}

std::string WriteDeflectionPlot(const std::string& experiment, const std::vector<PlotRun>& runs,
                                const std::string& out_dir, const MotionWindow& window, int width, int height) {
  RequireGnuplot();
  if (runs.empty()) throw RenderError("no runs for the deflection plot");
  std::vector<std::vector<double>> time(runs.size()), z(runs.size());
  for (size_t i = 0; i < runs.size(); ++i) ReadTipZ(runs[i].csv, time[i], z[i]);
  // Each run against its own configuration's unloaded run: the last reference before it in the list
  // (the first one if none is before it). The paper's configuration rests 7.9 mm below ours unloaded.
  auto reference_of = [&](size_t i) {
    int r = -1;
    for (size_t k = 0; k < runs.size(); ++k) {
      if (!runs[k].reference) continue;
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
    if (runs[i].reference) continue;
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
    titles.push_back({fmt::format("{}$run{} using 1:2 with lines lw 2 title '{} (dz {:+.2f} mm, mean of the last "
                                  "{:g} s{}",
                                  titles.empty() ? "" : ", ", i, Quoted(runs[i].name),
                                  std::isfinite(settled) ? settled : last, studies::kSettleWindow, motion),
                      r});
  }
  // Each run's reference in its key only when there are several (the title names a single one): a
  // key too wide for the plot is dropped by gnuplot.
  for (const auto& [title, r] : titles) {
    plot += title + (used.size() > 1 && r >= 0 ? "; vs " + Quoted(runs[r].name) : "") + ")'";
  }
  std::string reference;
  for (int r : used) reference += (reference.empty() ? "the " : " or the ") + Quoted(runs[r].name);
  reference = used.empty() ? fmt::format("{}'s tip z at t = 0", runs[0].name) : reference + " run's tip z";
  const std::string png = fmt::format("{}/{}_deflection.png", out_dir, experiment);
  // The motion's window, where its metrics are measured (studies::MotionWindow), shaded.
  const std::string shade =
      std::isfinite(window.first) && window.second > window.first
          ? fmt::format("set object 1 rect from {:.3f}, graph 0 to {:.3f}, graph 1 fc rgb '#ececec' fs solid noborder behind\n"
                        "set label 1 'motion window {:.1f}-{:.1f} s' at {:.3f}, graph 0.96 offset 0.5,0\n",
                        window.first, window.second, window.first, window.second, window.first)
          : std::string();
  Gnuplot(fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\nset key below font 'sans,10'\n{}{}"
                      "set title '{}: dz, the tip z minus {} (the deflection is -dz)'\nset xlabel 'time [s]'\n"
                      "set ylabel 'dz = tip z - reference [mm]'\nplot {}, 0 with lines lw 1 lc rgb '#222222' notitle\n",
                      width, height, shade, data, Quoted(experiment), Quoted(reference), plot),
          png);
  return png;
}

std::vector<std::string> WriteDistributionPlots(const std::string& sweep,
                                                const std::vector<std::pair<std::string, std::vector<double>>>& metrics,
                                                const std::string& out_dir, int width, int height) {
  RequireGnuplot();
  std::vector<std::string> out;
  for (const auto& [metric, values] : metrics) {
    if (values.empty()) continue;
    const studies::Distribution d = studies::Describe(values);
    // Sturges' rule: ceil(log2 n) + 1 bins over [min, max] (a width of 1% of |min|, or 1, if all are equal).
    const int bins = static_cast<int>(std::ceil(std::log2(static_cast<double>(values.size())))) + 1;
    const double span = d.max > d.min ? d.max - d.min : (d.min != 0 ? 0.01 * std::abs(d.min) : 1.0);
    const double lo = d.max > d.min ? d.min : d.min - span / 2, w = span / bins;
    std::vector<int> counts(bins, 0);
    for (double v : values) ++counts[std::clamp(static_cast<int>(std::floor((v - lo) / w)), 0, bins - 1)];
    std::string data = "$counts << EOD\n";
    for (int i = 0; i < bins; ++i) data += fmt::format("{:.17g} {}\n", lo + (i + 0.5) * w, counts[i]);
    data += "EOD\n";
    auto mark = [&](double x, const char* colour) {
      return fmt::format("set arrow from {:.17g}, graph 0 to {:.17g}, graph 1 nohead front lw 2 lc rgb '{}'\n", x, x, colour);
    };
    out.push_back(fmt::format("{}/distribution_{}.png", out_dir, metric));
    Gnuplot(fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\n{}"
                        "set title '{}: {} ({} values; mean {:.6g})'\nset xlabel '{}'\nset ylabel 'cases'\n"
                        "set yrange [0:{}]\nset style fill solid 0.5\nset boxwidth {:.17g}\n{}{}{}"
                        "plot $counts using 1:2 with boxes lc rgb '#4477aa' title 'cases per bin', "
                        "NaN with lines lw 2 lc rgb '#cc6677' title 'p5, p95 ({:.6g}, {:.6g})', "
                        "NaN with lines lw 2 lc rgb '#222222' title 'median ({:.6g})'\n",
                        width, height, data, Quoted(sweep), metric, d.count, d.mean, metric, 1.35 * *std::max_element(counts.begin(), counts.end()), w * 0.95, mark(d.p5, "#cc6677"),
                        mark(d.median, "#222222"), mark(d.p95, "#cc6677"), d.p5, d.p95, d.median),
            out.back());
  }
  return out;
}

std::vector<std::string> WriteSweepPlots(const std::string& sweep, const nlohmann::ordered_json& rows,
                                         const std::string& out_dir, int width, int height) {
  if (!rows.is_array() || rows.empty() || !rows[0].contains("varied") || !rows[0]["varied"].is_object()) return {};
  std::vector<std::string> keys;
  for (const auto& [k, v] : rows[0]["varied"].items()) keys.push_back(k);
  if (keys.empty() || keys.size() > 2) return {};
  // Each key's distinct values in the order the cases give them, and where each is drawn: at its
  // number if all are numbers (sorted), else at its place in that order.
  struct Axis {
    std::vector<std::string> values;
    std::vector<double> at;
    std::vector<std::pair<double, double>> cell;  // a heatmap cell's extent about each value
    bool numeric = true;
  };
  std::vector<Axis> axes(keys.size());
  std::vector<std::vector<int>> index(rows.size(), std::vector<int>(keys.size()));
  for (size_t r = 0; r < rows.size(); ++r) {
    for (size_t k = 0; k < keys.size(); ++k) {
      const auto& varied = rows[r].value("varied", nlohmann::ordered_json::object());
      if (!varied.contains(keys[k]) || !varied[keys[k]].is_string()) return {};
      const std::string v = varied[keys[k]].get<std::string>();
      auto& vals = axes[k].values;
      auto it = std::find(vals.begin(), vals.end(), v);
      if (it == vals.end()) it = vals.insert(vals.end(), v);
      index[r][k] = static_cast<int>(it - vals.begin());
    }
  }
  for (auto& a : axes) {
    for (size_t i = 0; i < a.values.size(); ++i) {
      const auto x = ParseNumber(a.values[i]);
      if (!x) a.numeric = false;
      a.at.push_back(x ? *x : 0.0);
    }
    if (!a.numeric)
      for (size_t i = 0; i < a.values.size(); ++i) a.at[i] = static_cast<double>(i);
    // Cells whose edges sit halfway to the neighbouring values, so that an uneven grid
    // (0.8, 0.9, 1.0, 1.2) keeps its spacing.
    std::vector<double> sorted = a.at;
    std::sort(sorted.begin(), sorted.end());
    for (double x : a.at) {
      const size_t j = std::lower_bound(sorted.begin(), sorted.end(), x) - sorted.begin();
      const double lo = j > 0 ? (sorted[j] - sorted[j - 1]) / 2 : (sorted.size() > 1 ? (sorted[1] - sorted[0]) / 2 : 0.5);
      const double hi = j + 1 < sorted.size() ? (sorted[j + 1] - sorted[j]) / 2 : lo;
      a.cell.emplace_back(x - lo, x + hi);
    }
  }
  // One case per value (one key), or per combination of a full grid (two keys).
  size_t cells = 1;
  for (const auto& a : axes) cells *= a.values.size();
  if (cells != rows.size()) return {};
  std::vector<int> seen(cells, 0);
  for (const auto& ix : index) {
    const size_t c = keys.size() == 1 ? ix[0] : ix[0] * axes[1].values.size() + ix[1];
    if (seen[c]++) return {};
  }
  RequireGnuplot();
  auto tics = [](const char* axis, const Axis& a) {
    if (a.numeric) return std::string();
    std::string t = fmt::format("set {}tics (", axis);
    for (size_t i = 0; i < a.values.size(); ++i) t += fmt::format("{}\"{}\" {}", i ? ", " : "", a.values[i], i);
    return t + ")\n";
  };
  std::vector<std::string> out;
  for (const auto& [metric, all] : studies::MetricValues(rows)) {
    if (all.empty()) continue;
    out.push_back(fmt::format("{}/sweep_{}.png", out_dir, metric));
    const std::string head = fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\n"
                                         "set title '{}: {}'\nset xlabel '{}'\n{}",
                                         width, height, Quoted(sweep), metric, Quoted(keys[0]), tics("x", axes[0]));
    auto value = [&](size_t r) { return rows[r].contains(metric) ? rows[r][metric] : nlohmann::ordered_json(nullptr); };
    if (keys.size() == 1) {
      std::vector<std::pair<double, double>> pts;
      for (size_t r = 0; r < rows.size(); ++r)
        if (value(r).is_number()) pts.emplace_back(axes[0].at[index[r][0]], value(r).get<double>());
      std::sort(pts.begin(), pts.end());
      std::string data = "$cases << EOD\n";
      for (const auto& [x, y] : pts) data += fmt::format("{:.17g} {:.17g}\n", x, y);
      data += "EOD\n";
      Gnuplot(head + data + fmt::format("set ylabel '{}'\nset offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n"
                                        "plot $cases using 1:2 with linespoints lw 2 pt 7 lc rgb '#4477aa' notitle\n",
                                        metric),
              out.back());
    } else {
      // A box per case over its cell (`with boxxyerror`), coloured by the value, the value written in.
      std::string boxes = "$boxes << EOD\n";
      for (size_t r = 0; r < rows.size(); ++r) {
        const auto v = value(r);
        const auto [x0, x1] = axes[0].cell[index[r][0]];
        const auto [y0, y1] = axes[1].cell[index[r][1]];
        boxes += fmt::format("{:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {}\n", axes[0].at[index[r][0]],
                             axes[1].at[index[r][1]], x0, x1, y0, y1,
                             v.is_number() ? fmt::format("{:.17g}", v.get<double>()) : "NaN");
      }
      boxes += "EOD\n";
      Gnuplot(head + boxes + fmt::format("set ylabel '{}'\n{}set cblabel '{}'\nset palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n"
                                         "set style fill solid 1.0 noborder\nunset grid\nset autoscale fix\n"
                                         "plot $boxes using 1:2:3:4:5:6:7 with boxxyerror fc palette notitle, "
                                         "$boxes using 1:2:(sprintf('%.4g', $7)) with labels tc rgb '#ffffff' notitle\n",
                                         Quoted(keys[1]), tics("y", axes[1]), metric),
              out.back());
    }
  }
  return out;
}

std::string WriteStabilityPlot(const std::string& csv, double shipped_k_pl, double below, double above,
                               const std::string& png, int width, int height) {
  RequireGnuplot();
  // CSV columns (apps/stability_cmd.cc): 1 x_t, 3 margin, 10 k below, 11 its verdict, 12 k above, 13 its verdict.
  std::string runs;
  const struct {
    const char* verdict;
    const char* colour;
  } kinds[] = {{"decays", "#228833"}, {"persists", "#ee7733"}, {"grows", "#cc3311"}};
  for (int side = 0; side < 2; ++side) {
    for (const auto& k : kinds) {
      runs += fmt::format(", '{}' using 1:(strcol({}) eq '{}' ? ${} : NaN) with points pt {} ps 1.5 lc rgb '{}' "
                          "title '{:.2f} x: {}'",
                          Quoted(csv), side == 0 ? 11 : 13, k.verdict, side == 0 ? 10 : 12, side == 0 ? 7 : 9, k.colour,
                          side == 0 ? below : above, k.verdict);
    }
  }
  Gnuplot(fmt::format("set terminal pngcairo size {},{} font 'sans,12'\nset datafile separator ','\nset grid\n"
                      "set key below maxrows 3\nset logscale y\nset yrange [0.005:1]\nset offsets 0.1, 0.1, 0, 0\n"
                      "set title 'Stability of the dynamic compensator; nonlinear runs beside the margin'\n"
                      "set xlabel 'telescope length x_t [m]'\nset ylabel 'k_{{pL}} [1/bar]'\n"
                      "plot '{}' using 1:3 with linespoints lw 2 pt 5 lc rgb '#4477aa' title 'largest stable k_{{pL}} "
                      "(linearized)', {:.17g} with lines lw 2 dt 2 lc rgb '#222222' title 'shipped k_{{pL}} = {:.3g}'"
                      "{}\n",
                      width, height, Quoted(csv), shipped_k_pl, shipped_k_pl, runs),
          png);
  return png;
}

}  // namespace crane::renders
