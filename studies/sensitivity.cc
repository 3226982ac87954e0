#include "studies/sensitivity.h"

#include <fmt/format.h>

#include "core/atomic_file.h"

namespace crane::studies {
namespace {

using nlohmann::ordered_json;

SensitivityRow Summarize(const std::string& key, const std::string& distribution, const Spec& spec,
                         const BatchReport& r) {
  SensitivityRow row;
  row.key = key;
  row.distribution = distribution;
  row.cases = static_cast<int>(r.rows.size());
  row.out_of_spec = static_cast<int>(r.out_of_spec.size());
  for (const auto& c : r.rows) ++row.verdicts[c.value("verdict", std::string("faulted"))];
  for (const auto& b : spec.bounds) {
    std::vector<double> values;
    for (const auto& c : r.rows) {
      if (c.contains(b.metric) && c[b.metric].is_number()) values.push_back(c[b.metric].get<double>());
    }
    if (values.empty()) continue;  // every value null: the verdict counts and out_of_spec say why
    row.metrics[b.metric] = Describe(values);
    if (b.min) {
      size_t below = 0;
      for (double v : values) below += v < *b.min;
      row.below_min_share[b.metric] = static_cast<double>(below) / static_cast<double>(values.size());
    }
  }
  return row;
}

}  // namespace

SensitivityReport RunSensitivity(const std::string& sweep_path, size_t count, const BatchOptions& o) {
  const Sweep all = LoadSweep(sweep_path, {"", count});
  if (all.random_keys.empty()) throw ScenarioError(fmt::format("{}: --one-at-a-time needs a random block", sweep_path));
  SensitivityReport rep;
  rep.sweep = all.name;
  auto run = [&](const Sweep& s, const std::string& key, const std::string& dist, const std::string& dir) {
    BatchOptions b = o;
    b.out_dir = o.out_dir + "/" + dir;
    rep.rows.push_back(Summarize(key, dist, all.spec, RunBatch(s, b)));
  };
  for (const auto& [key, dist] : all.random_keys) run(LoadSweep(sweep_path, {key, count}), key, dist, key);
  run(all, "(all)", "", "all");

  ordered_json j = {{"sweep", rep.sweep}, {"file", sweep_path}, {"spec", SpecJson(all.spec)}, {"rows", ordered_json::array()}};
  std::string csv = "key,distribution,cases,out_of_spec,settled,not_settled,limit_cycle,diverged,faulted";
  for (const auto& b : all.spec.bounds) csv += fmt::format(",{0}_p5,{0}_median,{0}_p95,{0}_below_min_share", b.metric);
  csv += "\n";
  for (const auto& r : rep.rows) {
    ordered_json jr = {{"key", r.key}, {"distribution", r.distribution}, {"cases", r.cases}, {"out_of_spec", r.out_of_spec},
                       {"verdicts", r.verdicts}, {"metrics", ordered_json::object()}};
    csv += fmt::format("{},\"{}\",{},{}", r.key, r.distribution, r.cases, r.out_of_spec);
    for (const char* v : {"settled", "not_settled", "limit_cycle", "diverged", "faulted"}) {
      csv += fmt::format(",{}", r.verdicts.count(v) ? r.verdicts.at(v) : 0);
    }
    for (const auto& b : all.spec.bounds) {
      const auto m = r.metrics.find(b.metric);
      const auto below = r.below_min_share.find(b.metric);
      if (m == r.metrics.end()) {
        csv += ",,,,";
        continue;
      }
      const Distribution& d = m->second;
      jr["metrics"][b.metric] = {{"count", d.count}, {"p5", d.p5}, {"median", d.median}, {"p95", d.p95}};
      csv += fmt::format(",{:.6g},{:.6g},{:.6g},", d.p5, d.median, d.p95);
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
