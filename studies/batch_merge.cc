// crane batch-merge: shard folders' case summaries joined into one table, checked against the
// sweep's spec from the manifests.
#include <fmt/format.h>

#include <filesystem>
#include <map>

#include "studies/batch.h"
#include "studies/batch_tables.h"

namespace crane::studies {

using namespace batch_detail;  // WriteTables, ReadText
using nlohmann::ordered_json;
namespace fs = std::filesystem;

MergeReport MergeBatches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  MergeReport m;
  std::map<std::string, ordered_json> rows;
  std::map<std::string, std::string> where;
  std::vector<std::string> keys;
  size_t total = 0;
  std::string sweep;
  ordered_json seed;  // the random block's seed, null without one: shards of other draws do not merge
  Spec spec;          // the sweep's, from the first manifest: the statistics are checked on the merge
  for (const auto& d : dirs) {
    const auto manifest = ordered_json::parse(ReadText(d + "/manifest.json"), nullptr, false);
    if (manifest.is_discarded() || !manifest.is_object() || !manifest.contains("sweep") ||
        !manifest.contains("cases") || !manifest.contains("varied") || !manifest.contains("shard_cases")) {
      throw InputError(fmt::format("{}: no readable manifest.json (not a batch folder)", d));
    }
    if (sweep.empty()) {
      sweep = manifest["sweep"].get<std::string>();
      total = manifest["cases"].get<size_t>();
      keys = manifest["varied"].get<std::vector<std::string>>();
      seed = manifest.value("seed", ordered_json(nullptr));
      spec = SpecFromJson(manifest.value("spec", ordered_json(nullptr)));
    } else if (manifest["sweep"] != sweep || manifest["cases"].get<size_t>() != total) {
      throw InputError(fmt::format("{}: holds sweep '{}' ({} cases), not '{}' ({} cases)", d,
                                   manifest["sweep"].get<std::string>(), manifest["cases"].get<size_t>(), sweep,
                                   total));
    } else if (manifest.value("seed", ordered_json(nullptr)) != seed) {
      throw InputError(fmt::format("{}: holds sweep '{}' drawn with seed {}, not {}", d, sweep,
                                   manifest.value("seed", ordered_json(nullptr)).dump(), seed.dump()));
    }
    for (const auto& id : manifest["shard_cases"]) {
      const std::string c = id.get<std::string>();
      const auto row = ordered_json::parse(ReadText(d + "/" + c + "/summary.json"), nullptr, false);
      if (row.is_discarded()) continue;  // not complete: reported missing below
      if (rows.count(c)) {
        m.duplicates.push_back(fmt::format("{} (in {} and {})", c, where[c], d));
        continue;
      }
      ordered_json shown = row;
      shown.erase("scenario_yaml");
      rows[c] = shown;
      where[c] = d;
    }
  }
  for (size_t i = 0; i < total; ++i) {
    const std::string c = fmt::format("case-{:04d}", i);
    if (rows.count(c))
      m.rows.push_back(rows[c]);
    else
      m.missing.push_back(c);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(fmt::format("{}: cannot create the output folder: {}", out_dir, ec.message()));
  m.sweep = sweep;
  static_cast<BatchTables&>(m) = WriteTables(sweep, m.rows, keys, spec, out_dir);
  return m;
}

}  // namespace crane::studies
