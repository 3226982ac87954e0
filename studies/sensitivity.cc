#include "studies/sensitivity.h"

#include <fmt/format.h>

#include "core/atomic_file.h"

namespace crane::studies {
namespace {

using nlohmann::ordered_json;

// The batch's own tables: its verdict counts and statistics; only the share below a spec's min is new.
SensitivityRow Summarize(const std::string& key, const std::string& distribution, const Spec& spec,
                         const BatchReport& r) {
  SensitivityRow row;
  row.key = key;
  row.distribution = distribution;
  row.cases = static_cast<int>(r.rows.size());
  row.out_of_spec = static_cast<int>(r.out_of_spec.size());
  row.verdicts = r.verdicts;
  for (const auto& b : spec.bounds) {
    if (!r.statistics.contains(b.metric)) continue;  // every value null: the verdicts and out_of_spec say why
    row.metrics[b.metric] = r.statistics[b.metric];
    if (b.min) {
      size_t below = 0;
      for (const auto& c : r.rows)
        below += c.contains(b.metric) && c[b.metric].is_number() && c[b.metric].get<double>() < *b.min;
      row.below_min_share[b.metric] = static_cast<double>(below) / r.statistics[b.metric]["count"].get<double>();
    }
  }
  return row;
}

}  // namespace

SensitivityReport RunSensitivity(const std::string& sweep_path, size_t count, const BatchOptions& o) {
  const Sweep all = LoadSweep(sweep_path, {"", count});
  if (all.random_keys.empty()) throw InputError(fmt::format("{}: --one-at-a-time needs a random block", sweep_path));
  SensitivityReport rep;
  rep.sweep = all.name;
  auto run = [&](const Sweep& s, const std::string& key, const std::string& dist, const std::string& dir) {
    BatchOptions b = o;
    b.out_dir = o.out_dir + "/" + dir;
    rep.rows.push_back(Summarize(key, dist, all.spec, RunBatch(s, b)));
  };
  for (const auto& [key, dist] : all.random_keys) run(LoadSweep(sweep_path, {key, count}), key, dist, key);
  run(all, "(all)", "", "all");

  ordered_json j = {
      {"sweep", rep.sweep}, {"file", sweep_path}, {"spec", SpecJson(all.spec)}, {"rows", ordered_json::array()}};
  std::string csv = "key,distribution,cases,out_of_spec,settled,not_settled,limit_cycle,diverged,faulted";
  for (const auto& b : all.spec.bounds) csv += fmt::format(",{0}_p5,{0}_median,{0}_p95,{0}_below_min_share", b.metric);
  csv += "\n";
  for (const auto& r : rep.rows) {
    ordered_json jr = {{"key", r.key},           {"distribution", r.distribution},
                       {"cases", r.cases},       {"out_of_spec", r.out_of_spec},
                       {"verdicts", r.verdicts}, {"metrics", ordered_json::object()}};
    csv += fmt::format("{},\"{}\",{},{}", r.key, r.distribution, r.cases, r.out_of_spec);
    for (const char* v : {"settled", "not_settled", "limit_cycle", "diverged", "faulted"}) {
      csv += fmt::format(",{}", r.verdicts.value(v, 0));
    }
    for (const auto& b : all.spec.bounds) {
      const auto below = r.below_min_share.find(b.metric);
      if (!r.metrics.contains(b.metric)) {
        csv += ",,,,";
        continue;
      }
      const auto& d = r.metrics[b.metric];
      jr["metrics"][b.metric] = {{"count", d["count"]}, {"p5", d["p5"]}, {"median", d["median"]}, {"p95", d["p95"]}};
      csv += fmt::format(",{:.6g},{:.6g},{:.6g},", d["p5"].get<double>(), d["median"].get<double>(),
                         d["p95"].get<double>());
      if (below != r.below_min_share.end()) {
        jr["metrics"][b.metric]["below_min_share"] = below->second;
        csv += fmt::format("{:.6g}", below->second);
      }
    }
    csv += "\n";
    j["rows"].push_back(jr);
  }
  rep.csv = o.out_dir + "/sensitivity.csv";
  rep.json = o.out_dir + "/sensitivity.json";
  io::WriteFileAtomically(rep.csv, csv);
  io::WriteFileAtomically(rep.json, j.dump(2) + "\n");
  return rep;
}

}  // namespace crane::studies
