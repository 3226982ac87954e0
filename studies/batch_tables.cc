#include "studies/batch_tables.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "studies/row_metrics.h"
#include "studies/statistics.h"

namespace crane::studies::batch_detail {

using nlohmann::ordered_json;

std::string ReadText(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The batch table: the varied keys, then the metrics.
// summary.json: {sweep, rows, verdicts, out_of_spec, statistics}; the statistics from studies/statistics.h.
// What it computed and wrote is the reports' BatchTables.
BatchTables WriteTables(const std::string& sweep, const ordered_json& rows, const std::vector<std::string>& keys,
                        const Spec& spec, const std::string& dir) {
  BatchTables t;
  std::vector<std::string> columns{"ok", "verdict", "verdict_reason", "in_spec", "spec_failures", "failure"};
  for (const auto& m : RowMetrics()) columns.push_back(m);
  columns.push_back("null_reasons");
  std::string csv = "case";
  for (const auto& k : keys) csv += "," + k;
  for (const auto& m : columns) csv += "," + m;
  csv += "\n";
  auto quoted = [](const std::string& s) {  // CSV: a field in quotes, quotes doubled
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  for (const auto& r : rows) {
    csv += r["case"].get<std::string>();
    for (const auto& k : keys) csv += "," + quoted(r["varied"].value(k, std::string()));
    for (const auto& m : columns) {
      const auto& v = r.contains(m) ? r[m] : ordered_json(nullptr);
      csv += ',';  // appended piecewise: "\"" + string + "\"" here set off GCC 12's false -Wrestrict
      if (m == "null_reasons" && v.is_object()) {
        std::string all;
        for (const auto& [k, why] : v.items()) all += (all.empty() ? "" : "; ") + k + ": " + why.get<std::string>();
        csv += quoted(all);
      } else if (v.is_string()) {
        csv += quoted(v.get<std::string>());
      } else if (!v.is_null()) {
        csv += v.dump();
      }
    }
    csv += "\n";
  }
  t.summary_csv = dir + "/summary.csv";
  t.summary_json = dir + "/summary.json";
  io::WriteFileAtomically(t.summary_csv, csv);
  // Cases per verdict, and the cases out of spec.
  t.verdicts = ordered_json::object();
  for (const char* v : {"settled", "limit_cycle", "diverged", "not_settled", "faulted"}) t.verdicts[v] = 0;
  for (const auto& r : rows) {
    const std::string v = r.value("verdict", std::string("faulted"));
    t.verdicts[v] = t.verdicts.value(v, 0) + 1;
    if (!r.value("in_spec", false)) {
      t.out_of_spec.push_back(fmt::format("{}: {}", r["case"].get<std::string>(),
                                          r.value("spec_failures", std::string("no spec result"))));
    }
  }
  t.statistics = Statistics(rows);
  t.statistics_out_of_spec = CheckSpecStatistics(spec, t.statistics);
  const ordered_json summary = {
      {"sweep", sweep},
      {"rows", rows},
      {"verdicts", t.verdicts},
      {"out_of_spec",
       {{"count", t.out_of_spec.size()}, {"cases", t.out_of_spec}, {"statistics", t.statistics_out_of_spec}}},
      {"statistics", t.statistics}};
  io::WriteFileAtomically(t.summary_json, summary.dump(2) + "\n");
  return t;
}

}  // namespace crane::studies::batch_detail
