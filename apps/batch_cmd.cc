// crane batch SWEEP / crane batch-merge DIR...: sweeps of scenario files,
// in parallel, resumable, sliced for Slurm job arrays.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include "apps/cli.h"
#include "controller/estimator/estimator.h"
#include "renders/gl_context.h"
#include "renders/plots.h"
#include "studies/batch.h"
#include "studies/sensitivity.h"
#include "studies/statistics.h"

namespace crane::apps {

namespace {
struct BatchArgs {
  std::string sweep, out, shard, only, calibrations;
  int jobs = 0;
  size_t count = 0;
  bool one_at_a_time = false, json = false;
};
struct MergeArgs {
  std::vector<std::string> dirs;
  std::string out;
  bool json = false;
};

// summary.json's statistics as a table, a histogram per metric and the metrics over the varied keys
// into the output folder
// (gnuplot; without it, said and skipped: the batch's results are its tables).
// Cases per verdict (summary.json's) and the cases out of spec.
void ReportVerdicts(const nlohmann::ordered_json& verdicts, size_t cases, const std::vector<std::string>& out_of_spec,
                    const std::vector<std::string>& statistics_out_of_spec) {
  fmt::print("verdicts:");
  for (const auto& [v, n] : verdicts.items()) fmt::print(" {} {}", v, n.get<int>());
  fmt::print("\n{} of {} cases out of spec{}\n", out_of_spec.size(), cases, out_of_spec.empty() ? "" : ":");
  for (const auto& c : out_of_spec) fmt::print("  {}\n", c);
  for (const auto& c : statistics_out_of_spec) fmt::print("the batch's statistics out of spec: {}\n", c);
}

// The plots' files; with `json`, the table is left to the caller's JSON and nothing is printed
// but the errors.
std::vector<std::string> ReportStatistics(const std::string& sweep, const nlohmann::ordered_json& rows,
                                          const nlohmann::ordered_json& stats, const std::string& dir, bool json) {
  std::vector<std::string> plots;
  if (!renders::GnuplotAvailable()) {
    fmt::print(json ? stderr : stdout,
               "gnuplot is not installed: no distribution plots (apt-get install gnuplot-nox)\n");
  } else {
    try {
      renders::PlotSet drawn = renders::WriteDistributionPlots(sweep, studies::MetricValues(rows), dir);
      // Over the varied keys, when there are one or two that form a grid.
      const renders::PlotSet over_keys = renders::WriteSweepPlots(sweep, rows, dir);
      drawn.written.insert(drawn.written.end(), over_keys.written.begin(), over_keys.written.end());
      drawn.not_drawn.insert(drawn.not_drawn.end(), over_keys.not_drawn.begin(), over_keys.not_drawn.end());
      plots = drawn.written;
      for (const auto& why : drawn.not_drawn) fmt::print(json ? stderr : stdout, "{}\n", why);
    } catch (const renders::RenderError& e) {  // the tables are written: a plot that fails is reported, not fatal
      fmt::print(stderr, "crane batch: no distribution plots: {}\n", e.what());
    }
  }
  if (json) return plots;
  fmt::print("statistics ({} rows; p5, p95: percentiles by linear interpolation, type 7):\n", rows.size());
  // The metric column as wide as the longest name; each row's numbers to 4 significant digits of its
  // largest value, with the same decimals, aligned on the point.
  static constexpr const char* kColumns[] = {"mean", "min", "p5", "median", "p95", "max"};
  size_t name_width = 6;
  for (const auto& [metric, s] : stats.items()) name_width = std::max(name_width, metric.size());
  fmt::print("{:<{}} {:>6}", "metric", name_width, "count");
  for (const char* k : kColumns) fmt::print(" {:>13}", k);
  fmt::print("\n");
  for (const auto& [metric, s] : stats.items()) {
    std::vector<double> row;
    for (const char* k : kColumns) row.push_back(s[k].get<double>());
    const int decimals = renders::DecimalsFor(row);
    fmt::print("{:<{}} {:>6}", metric, name_width, s["count"].get<size_t>());
    for (double v : row) fmt::print(" {:>13.{}f}", v, decimals);
    fmt::print("\n");
  }
  for (const auto& png : plots) fmt::print("wrote {}\n", png);
  return plots;
}

// --json: what the tables print, as one object (summary.json's statistics and verdicts).
nlohmann::ordered_json ReportJson(const nlohmann::ordered_json& verdicts, const std::vector<std::string>& out_of_spec,
                                  const std::vector<std::string>& statistics_out_of_spec,
                                  const nlohmann::ordered_json& stats, const std::string& csv, const std::string& json,
                                  const std::vector<std::string>& plots) {
  return {
      {"verdicts", verdicts},
      {"out_of_spec", {{"count", out_of_spec.size()}, {"cases", out_of_spec}, {"statistics", statistics_out_of_spec}}},
      {"statistics", stats},
      {"summary_csv", csv},
      {"summary_json", json},
      {"plots", plots}};
}

std::string ReadFile(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

int RunOneAtATime(const BatchArgs& a) {
  if (!a.only.empty()) throw InputError("--only and --one-at-a-time: choose one");
  if (!a.shard.empty()) throw InputError("--one-at-a-time runs whole batches: no --shard");
  studies::BatchOptions b;
  b.jobs = a.jobs;
  const std::string name = studies::LoadSweep(a.sweep, {"", a.count}).name;
  b.out_dir = a.out.empty() ? "out/batch/" + name + "-sensitivity" : a.out;
  b.progress = [](int done, int failed, int total) {
    if (done == total) fmt::print(stderr, "batch: {}/{} done, {} not settled\n", done, total, failed);
  };
  const studies::SensitivityReport r = studies::RunSensitivity(a.sweep, a.count, b);
  if (a.json) {  // the table's JSON, as written
    fmt::print("{}\n", nlohmann::ordered_json::parse(ReadFile(r.json)).dump(2));
    return 0;
  }
  fmt::print("sensitivity of {} one key at a time ({} cases each):\n", r.sweep,
             r.rows.empty() ? 0 : r.rows.back().cases);
  for (const auto& row : r.rows) {
    fmt::print("{:<34} {:<30} out of spec {:>4}/{:<4} settled {:>4}", row.key, row.distribution, row.out_of_spec,
               row.cases, row.verdicts.value("settled", 0));
    for (const auto& [metric, d] : row.metrics.items()) {
      fmt::print("  {} p5/median/p95 {:.4g}/{:.4g}/{:.4g}", metric, d["p5"].get<double>(), d["median"].get<double>(),
                 d["p95"].get<double>());
      if (row.below_min_share.count(metric)) fmt::print(" ({:.1f}% below min)", 100.0 * row.below_min_share.at(metric));
    }
    fmt::print("\n");
  }
  fmt::print("wrote {}\nwrote {}\n", r.csv, r.json);
  return 0;
}
}  // namespace

Action AddBatch(CLI::App& sub) {
  auto o = std::make_shared<BatchArgs>();
  sub.add_option("sweep", o->sweep, "Sweep file (docs/scenario.md)")->required();
  sub.add_option("--out", o->out, "Output folder (default: out/batch/<sweep name>)");
  sub.add_option("--jobs", o->jobs, "Cases in parallel (default: one per core)")->check(CLI::NonNegativeNumber);
  sub.add_option("--shard", o->shard, "Run the I-th of N slices, I/N (default: from SLURM_ARRAY_TASK_ID, else all)");
  sub.add_option("--only", o->only, "Draw this random key alone; every other keeps the base scenario's value");
  sub.add_option("--count", o->count, "The random block's first N draws instead of its count")
      ->check(CLI::PositiveNumber);
  sub.add_option("--calibrations", o->calibrations,
                 "Folder of the cases' self-calibrations (calibration.campaign), kept and reused\n"
                 "(default: <out>/calibrations; another sweep over the same cranes can share it)");
  sub.add_flag("--one-at-a-time", o->one_at_a_time,
               "Sensitivity: a batch per random key drawn alone, then all together, into the output folder's\n"
               "<key>/ and all/; one table of each one's verdicts, cases out of spec and spec'd metrics\n"
               "(sensitivity.csv, sensitivity.json). Exit 0 when every batch ran: out of spec is its result");
  sub.add_flag("--json", o->json, "Print the report (counts, verdicts, cases out of spec, statistics, files) as JSON");
  sub.footer("Cases already complete in the output folder are skipped: rerun the same command after an interruption.\n"
             "Exit codes: 0 every case met the sweep's spec (without `spec:`, every case settled), 1 some case\n"
             "did not (each listed, and recorded in the summary), 2 bad input.");
  return [o]() -> int {
    if (o->one_at_a_time) return RunOneAtATime(*o);
    const studies::Sweep sweep = studies::LoadSweep(o->sweep, {o->only, o->count});
    studies::BatchOptions b;
    b.shard = studies::ParseShard(o->shard);
    b.jobs = o->jobs;
    b.calibrations = o->calibrations;
    b.out_dir = o->out.empty() ? "out/batch/" + sweep.name + (o->only.empty() ? "" : "-only-" + o->only) : o->out;
    const bool tty = isatty(fileno(stderr));
    const auto start = std::chrono::steady_clock::now();
    b.progress = [&](int done, int failed, int total) {
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (tty) {
        const int width = 30, full = total ? width * done / total : width;
        fmt::print(stderr, "\r[{}{}] {}/{} done, {} not settled, {:.0f} s left   ", std::string(full, '#'),
                   std::string(width - full, '.'), done, total, failed, s / done * (total - done));
        if (done == total) fmt::print(stderr, "\n");
      } else {
        fmt::print(stderr, "batch: {}/{} done, {} not settled\n", done, total, failed);
      }
    };
    const studies::BatchReport r = studies::RunBatch(sweep, b);
    if (o->json) {
      nlohmann::ordered_json j = {{"sweep", sweep.name}, {"shard", fmt::format("{}/{}", b.shard.index, b.shard.count)},
                                  {"cases", r.total}, {"ran", r.ran}, {"skipped", r.skipped}, {"not_settled", r.failed},
                                  {"plants", r.plants}, {"models_compiled", r.models_compiled}};  // one per plant
      j.update(ReportJson(r.verdicts, r.out_of_spec, r.statistics_out_of_spec, r.statistics, r.summary_csv,
                          r.summary_json, ReportStatistics(sweep.name, r.rows, r.statistics, b.out_dir, true)));
      fmt::print("{}\n", j.dump(2));
      return r.out_of_spec.empty() && r.statistics_out_of_spec.empty() ? 0 : 1;
    }
    fmt::print("sweep {} (shard {}/{}): {} cases, {} run, {} already complete, {} not settled\n"
               "models compiled: {} ({} distinct plants: MJCF file and plugin overrides)\nwrote {}\nwrote {}\n",
               sweep.name, b.shard.index, b.shard.count, r.total, r.ran, r.skipped, r.failed, r.models_compiled,
               r.plants, r.summary_csv, r.summary_json);
    ReportStatistics(sweep.name, r.rows, r.statistics, b.out_dir, false);
    ReportVerdicts(r.verdicts, r.rows.size(), r.out_of_spec, r.statistics_out_of_spec);
    return r.out_of_spec.empty() && r.statistics_out_of_spec.empty() ? 0 : 1;
  };
}

Action AddBatchMerge(CLI::App& sub) {
  auto o = std::make_shared<MergeArgs>();
  sub.add_option("dirs", o->dirs, "Batch output folders (shards of one sweep)")->required();
  sub.add_option("--out", o->out, "Folder for the merged summary")->required();
  sub.add_flag("--json", o->json,
               "Print the report (missing and duplicate cases, verdicts, statistics, files) as JSON");
  return [o]() -> int {
    const auto m = studies::MergeBatches(o->dirs, o->out);
    const bool ok =
        m.missing.empty() && m.duplicates.empty() && m.out_of_spec.empty() && m.statistics_out_of_spec.empty();
    if (o->json) {
      nlohmann::ordered_json j = {{"sweep", m.sweep}, {"cases", m.rows.size()}, {"folders", o->dirs.size()},
                                  {"missing", m.missing}, {"duplicates", m.duplicates}};
      j.update(ReportJson(m.verdicts, m.out_of_spec, m.statistics_out_of_spec, m.statistics, m.summary_csv,
                          m.summary_json, ReportStatistics(m.sweep, m.rows, m.statistics, o->out, true)));
      fmt::print("{}\n", j.dump(2));
      return ok ? 0 : 1;
    }
    fmt::print("merged {} cases from {} folders\n", m.rows.size(), o->dirs.size());
    for (const auto& c : m.missing) fmt::print("missing: {}\n", c);
    for (const auto& c : m.duplicates) fmt::print("duplicate: {}\n", c);
    fmt::print("wrote {}\nwrote {}\n", m.summary_csv, m.summary_json);
    ReportStatistics(m.sweep, m.rows, m.statistics, o->out, false);
    ReportVerdicts(m.verdicts, m.rows.size(), m.out_of_spec, m.statistics_out_of_spec);
    return ok ? 0 : 1;
  };
}

}  // namespace crane::apps
