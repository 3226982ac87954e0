// A batch's tables, shared by a run (studies/batch.cc) and a merge of shards
// (studies/batch_merge.cc); internal to the batch's files.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "studies/batch.h"

namespace crane::studies::batch_detail {

// summary.csv and summary.json in `dir`: the varied keys, then the metrics, the verdicts, the
// cases out of spec and the statistics (studies/statistics.h).
BatchTables WriteTables(const std::string& sweep, const nlohmann::ordered_json& rows,
                        const std::vector<std::string>& keys, const Spec& spec, const std::string& dir);
// A file's text, "" when it cannot be read (a case not complete, a folder not a batch's).
std::string ReadText(const std::string& path);

}  // namespace crane::studies::batch_detail
