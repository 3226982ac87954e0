// A batch's plots (histograms, the metrics over the sweep's keys) and crane stability's.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/number.h"
#include "renders/gl_context.h"
#include "renders/plots.h"
#include "renders/ticks.h"
#include "scenario/keys.h"
#include "studies/statistics.h"

namespace crane::renders {
namespace {

// "X is V in all N cases: no FILE" when every value is the same (a plot of it would show one bar or a
// flat line, and gnuplot warns of the empty range); "" otherwise.
std::string Constant(const std::string& metric, const std::vector<double>& values, const std::string& png) {
  if (values.empty() || std::any_of(values.begin(), values.end(), [&](double v) { return v != values[0]; })) return "";
  return fmt::format("{} is {:.{}f} in all {} cases: no {}", metric, values[0], DecimalsFor(values), values.size(),
                     png);
}

}  // namespace

std::string MetricAxisLabel(const std::string& metric) {
  static const std::pair<const char*, const char*> kSuffixes[] = {
      {"_rad_s", "rad/s"}, {"_mm", "mm"}, {"_pct", "%"}, {"_kg", "kg"}, {"_m", "m"}, {"_s", "s"},
      {"_ratio", "-"},     {"_gain", "-"}, {"_gain_lower_bound", "-"}};
  for (const auto& [suffix, unit] : kSuffixes)
    if (metric.ends_with(suffix)) return fmt::format("{} [{}]", metric, unit);
  return metric;
}

std::string KeyAxisLabel(const std::string& key) {
  const scenario::Key* k = scenario::FindKey(key);
  return k && !k->unit.empty() ? fmt::format("{} [{}]", key, k->unit) : key;
}

int DecimalsFor(const std::vector<double>& values) {
  double most = 0.0;
  for (double v : values)
    if (std::isfinite(v)) most = std::max(most, std::abs(v));
  if (most == 0.0) return 0;
  return std::clamp(3 - static_cast<int>(std::floor(std::log10(most))), 0, 9);
}

std::string HistogramScript(const std::string& sweep, const std::string& metric, const std::vector<double>& values,
                            int width, int height) {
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
    return fmt::format("set arrow from {:.17g}, graph 0 to {:.17g}, graph 1 nohead front lw 2 lc rgb '{}'\n", x, x,
                       colour);
  };
  // Counts: whole-number ticks, room above the tallest bar for the key.
  const Ticks count = RoundTicks(0.0, 1.35 * *std::max_element(counts.begin(), counts.end()), 5, 1.0);
  const int dec = DecimalsFor(values);
  return fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\n{}"
                     "set title '{}: {} ({} values; mean {:.{}f})'\nset xlabel '{}'\nset ylabel 'cases'\n"
                     "set yrange [0:{:g}]\nset ytics {:g}\nset format y '%.0f'\nset style fill solid 0.5\n"
                     "set boxwidth {:.17g}\n{}{}{}"
                     "plot $counts using 1:2 with boxes lc rgb '#4477aa' title 'cases per bin', "
                     "NaN with lines lw 2 lc rgb '#cc6677' title 'p5, p95 ({:.{}f}, {:.{}f})', "
                     "NaN with lines lw 2 lc rgb '#222222' title 'median ({:.{}f})'\n",
                     width, height, data, Quoted(sweep), metric, d.count, d.mean, dec, MetricAxisLabel(metric),
                     count.hi, count.step, w * 0.95, mark(d.p5, "#cc6677"), mark(d.median, "#222222"),
                     mark(d.p95, "#cc6677"), d.p5, dec, d.p95, dec, d.median, dec);
}

PlotSet WriteDistributionPlots(const std::string& sweep,
                               const std::vector<std::pair<std::string, std::vector<double>>>& metrics,
                               const std::string& out_dir, int width, int height) {
  RequireGnuplot();
  PlotSet out;
  for (const auto& [metric, values] : metrics) {
    if (values.empty()) continue;
    const std::string png = fmt::format("{}/distribution_{}.png", out_dir, metric);
    if (const std::string why = Constant(metric, values, png); !why.empty()) {
      out.not_drawn.push_back(why);
      continue;
    }
    out.written.push_back(png);
    Gnuplot(HistogramScript(sweep, metric, values, width, height), png);
  }
  return out;
}

PlotSet WriteSweepPlots(const std::string& sweep, const nlohmann::ordered_json& rows, const std::string& out_dir,
                        int width, int height) {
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
      const double lo =
          j > 0 ? (sorted[j] - sorted[j - 1]) / 2 : (sorted.size() > 1 ? (sorted[1] - sorted[0]) / 2 : 0.5);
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
  PlotSet out;
  for (const auto& [metric, all] : studies::MetricValues(rows)) {
    if (all.empty()) continue;
    const std::string png = fmt::format("{}/sweep_{}.png", out_dir, metric);
    if (const std::string why = Constant(metric, all, png); !why.empty()) {
      out.not_drawn.push_back(why);
      continue;
    }
    out.written.push_back(png);
    const std::string head = fmt::format("set terminal pngcairo noenhanced size {},{} font 'sans,12'\nset grid\n"
                                         "set title '{}: {}'\nset xlabel '{}'\n{}",
                                         width, height, Quoted(sweep), metric, Quoted(KeyAxisLabel(keys[0])),
                                         tics("x", axes[0]));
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
                                        MetricAxisLabel(metric)),
              png);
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
      Gnuplot(head + boxes +
                  fmt::format("set ylabel '{}'\n{}set cblabel '{}'\nset palette defined (0 '#440154', 0.25 '#3b528b', "
                              "0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n"
                              "set style fill solid 1.0 noborder\nunset grid\nset autoscale fix\n"
                              "plot $boxes using 1:2:3:4:5:6:7 with boxxyerror fc palette notitle, "
                              "$boxes using 1:2:(sprintf('%.4g', $7)) with labels tc rgb '#ffffff' notitle\n",
                              Quoted(KeyAxisLabel(keys[1])), tics("y", axes[1]), MetricAxisLabel(metric)),
              png);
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
