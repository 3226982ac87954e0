#include "sim/batch.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "sim/model.h"
#include "sim/paper_experiments.h"

namespace crane::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& what) {
  throw ScenarioError(fmt::format("{}:{}: {}: {}", file, at.Mark().line + 1, key, what));
}

// The values of one varied key: a list, or a range {from, to, step, end}.
std::vector<YAML::Node> Values(const std::string& file, const std::string& key, const YAML::Node& v) {
  std::vector<YAML::Node> out;
  if (v.IsSequence()) {
    if (v.size() == 0) Fail(file, v, key, "an empty list of values");
    for (const auto& x : v) out.push_back(x);
    return out;
  }
  if (!v.IsMap()) Fail(file, v, key, "expected a list of values or a range {from, to, step, end}");
  for (const auto& kv : v) {
    const auto k = kv.first.as<std::string>();
    if (k != "from" && k != "to" && k != "step" && k != "end") Fail(file, kv.first, key + "." + k, "unknown key (from, to, step, end)");
  }
  auto num = [&](const char* k) {
    double d = 0;
    if (!v[k] || !YAML::convert<double>::decode(v[k], d) || !std::isfinite(d)) {
      Fail(file, v[k] ? v[k] : v, key + "." + k, "expected a number");
    }
    return d;
  };
  const double from = num("from"), to = num("to"), step = num("step");
  const std::string end = v["end"] ? v["end"].as<std::string>() : "inclusive";
  if (end != "inclusive" && end != "exclusive") Fail(file, v["end"], key + ".end", "expected inclusive or exclusive");
  if (!(step > 0) || !(to >= from)) Fail(file, v, key, "a range needs step > 0 and to >= from");
  const long n = static_cast<long>(std::floor((to - from) / step + 1e-9));
  if (n > 100000) Fail(file, v, key, "more than 100000 values");
  for (long i = 0; i <= n; ++i) {
    const double x = from + i * step;
    const bool at_end = std::abs(x - to) <= 1e-9 * std::max(1.0, std::abs(step));
    if (at_end && end == "exclusive") break;
    out.push_back(YAML::Node(fmt::format("{}", x)));  // shortest form: 0.03, not 0.0299999...
  }
  if (out.empty()) Fail(file, v, key, "the range has no values");
  return out;
}

void SetPath(YAML::Node root, const std::string& key, const YAML::Node& value) {
  std::vector<std::string> parts;
  std::stringstream s(key);
  for (std::string p; std::getline(s, p, '.');) parts.push_back(p);
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) chain.push_back(chain.back()[parts[i]]);
  chain.back()[parts.back()] = YAML::Clone(value);
}

std::string Text(const YAML::Node& v) {
  YAML::Emitter e;
  e.SetDoublePrecision(15);
  e << YAML::Flow << v;
  return e.c_str();
}

void WriteAtomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    f.flush();
    if (!f) throw ModelError(fmt::format("{}: cannot write", tmp));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw ModelError(fmt::format("{}: cannot write", path));
  }
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// The batch table: the varied keys, then the metrics.
void WriteTables(const ordered_json& rows, const std::vector<std::string>& keys, const std::string& dir,
                 std::string& csv_path, std::string& json_path) {
  static const char* metrics[] = {"ok", "failure", "final_tip_z_m", "static_deflection_mm", "damping_ratio",
                                  "settling_time_s", "simulated_s"};
  std::string csv = "case";
  for (const auto& k : keys) csv += "," + k;
  for (const char* m : metrics) csv += std::string(",") + m;
  csv += "\n";
  for (const auto& r : rows) {
    csv += r["case"].get<std::string>();
    for (const auto& k : keys) csv += ",\"" + r["varied"].value(k, std::string()) + "\"";
    for (const char* m : metrics) {
      const auto& v = r.contains(m) ? r[m] : ordered_json(nullptr);
      csv += "," + (v.is_null() ? std::string() : v.is_string() ? "\"" + v.get<std::string>() + "\"" : v.dump());
    }
    csv += "\n";
  }
  csv_path = dir + "/summary.csv";
  json_path = dir + "/summary.json";
  WriteAtomic(csv_path, csv);
  WriteAtomic(json_path, rows.dump(2) + "\n");
}

}  // namespace

Sweep LoadSweep(const std::string& path) {
  YAML::Node n;
  try {
    n = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ScenarioError(fmt::format("{}: cannot open the sweep file", path));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(fmt::format("{}:{}: not valid YAML: {}", path, e.mark.line + 1, e.msg));
  }
  if (!n.IsMap()) Fail(path, n, "(top level)", "expected a mapping with base, product, zip");
  for (const auto& kv : n) {
    const auto k = kv.first.as<std::string>();
    if (k != "base" && k != "name" && k != "product" && k != "zip") Fail(path, kv.first, k, "unknown key (base, name, product, zip)");
  }
  if (!n["base"] || !n["base"].IsScalar()) Fail(path, n, "base", "missing (the base scenario file)");
  const std::string dir = fs::path(path).parent_path().string();
  const std::string base_file = (fs::path(dir) / n["base"].Scalar()).lexically_normal().string();
  YAML::Node base;
  try {
    base = YAML::LoadFile(base_file);
  } catch (const YAML::Exception&) {
    Fail(path, n["base"], "base", fmt::format("cannot read the scenario '{}'", base_file));
  }
  Sweep s;
  s.file = path;
  s.name = n["name"] ? n["name"].as<std::string>() : fs::path(path).stem().string();
  // Product keys, then zip keys (equal lengths), in the file's order.
  std::vector<std::pair<std::string, std::vector<YAML::Node>>> product, zip;
  std::vector<YAML::Node> marks;
  for (const char* part : {"product", "zip"}) {
    if (!n[part]) continue;
    if (!n[part].IsMap()) Fail(path, n[part], part, "expected a mapping of key path -> values");
    for (const auto& kv : n[part]) {
      const auto key = kv.first.as<std::string>();
      if (std::find(s.varied_keys.begin(), s.varied_keys.end(), key) != s.varied_keys.end()) {
        Fail(path, kv.first, key, "varied twice");
      }
      s.varied_keys.push_back(key);
      marks.push_back(kv.first);
      (std::string(part) == "product" ? product : zip).push_back({key, Values(path, std::string(part) + "." + key, kv.second)});
    }
  }
  size_t zip_n = zip.empty() ? 1 : zip.front().second.size();
  for (const auto& [key, values] : zip) {
    if (values.size() != zip_n) Fail(path, n["zip"], "zip." + key, fmt::format("has {} values, the first zip key {}", values.size(), zip_n));
  }
  size_t total = zip_n;
  for (const auto& p : product) total *= p.second.size();
  if (total > 100000) Fail(path, n, "(top level)", fmt::format("{} cases, more than 100000", total));
  for (size_t c = 0; c < total; ++c) {
    YAML::Node node = YAML::Clone(base);
    SweepCase sc;
    sc.id = fmt::format("case-{:04d}", c);
    size_t rest = c / zip_n;
    // The last product key varies fastest.
    std::vector<size_t> pick(product.size());
    for (size_t i = product.size(); i-- > 0;) {
      pick[i] = rest % product[i].second.size();
      rest /= product[i].second.size();
    }
    int mark = 0;
    for (size_t i = 0; i < product.size(); ++i, ++mark) {
      const auto& v = product[i].second[pick[i]];
      SetPath(node, product[i].first, v);
      sc.varied.push_back({product[i].first, Text(v)});
    }
    for (const auto& [key, values] : zip) {
      SetPath(node, key, values[c % zip_n]);
      sc.varied.push_back({key, Text(values[c % zip_n])});
      ++mark;
    }
    try {
      sc.scenario = ParseScenario(node, base_file, fs::path(base_file).parent_path().string());
    } catch (const ScenarioError& e) {
      std::string what = e.what();
      for (size_t i = 0; i < s.varied_keys.size(); ++i) {
        if (what.find(s.varied_keys[i]) != std::string::npos) Fail(path, marks[i], s.varied_keys[i], fmt::format("{}: {}", sc.id, what));
      }
      throw ScenarioError(fmt::format("{}: {}: {}", path, sc.id, what));
    }
    sc.scenario.run.name = sc.id;
    s.cases.push_back(std::move(sc));
  }
  return s;
}

Shard ParseShard(const std::string& text) {
  Shard s;
  if (!text.empty()) {
    int i = 0, n = 0;
    char extra = 0;
    if (std::sscanf(text.c_str(), "%d/%d%c", &i, &n, &extra) != 2 || n < 1 || i < 1 || i > n) {
      throw ModelError(fmt::format("--shard {}: expected I/N with 1 <= I <= N", text));
    }
    return {i, n};
  }
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) return s;
  const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
  const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
  const int task = std::atoi(id), lo = min ? std::atoi(min) : 0, n = count ? std::atoi(count) : 1;
  if (n < 1 || task - lo < 0 || task - lo >= n) {
    throw ModelError(fmt::format("SLURM_ARRAY_TASK_ID {} does not fit SLURM_ARRAY_TASK_COUNT {} (min {})", task, n, lo));
  }
  return {task - lo + 1, n};
}

BatchReport RunBatch(const Sweep& sweep, const BatchOptions& o) {
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw ModelError(fmt::format("{}: cannot create the output folder: {}", o.out_dir, ec.message()));
  BatchReport report;
  std::vector<int> mine;
  for (int i = 0; i < static_cast<int>(sweep.cases.size()); ++i)
    if (o.shard.Owns(i)) mine.push_back(i);
  report.total = static_cast<int>(mine.size());

  // What this folder holds: the sweep, all its cases, this shard's.
  ordered_json manifest = {{"sweep", sweep.name}, {"file", sweep.file}, {"cases", sweep.cases.size()},
                           {"shard", fmt::format("{}/{}", o.shard.index, o.shard.count)}, {"varied", sweep.varied_keys}};
  ordered_json ids = ordered_json::array();
  for (int i : mine) ids.push_back(sweep.cases[i].id);
  manifest["shard_cases"] = ids;
  WriteAtomic(o.out_dir + "/manifest.json", manifest.dump(2) + "\n");

  // One compiled model and one estimator per distinct file, shared read-only.
  // (A case with other hydraulic parameters compiles its own: cached by file and overrides.)
  std::map<std::string, ModelPtr> models;
  std::map<std::string, std::unique_ptr<controller::DeflectionEstimator>> estimators;
  auto model_key = [](const Scenario& sc) {
    std::string k = sc.model_path.empty() ? DefaultModelPath() : sc.model_path;
    for (const auto& [inst, cfg] : sc.run.plugin_overrides)
      for (const auto& [key, value] : cfg) k += "|" + inst + "." + key + "=" + value;
    return k;
  };
  for (int i : mine) {
    const auto& sc = sweep.cases[i].scenario;
    const std::string m = sc.model_path.empty() ? DefaultModelPath() : sc.model_path;
    if (!models.count(model_key(sc))) models[model_key(sc)] = LoadModel(m, sc.run.plugin_overrides);
    if (sc.run.controller.static_compensation) {
      const std::string w = sc.weights_path.empty() ? DefaultWeightsPath() : sc.weights_path;
      if (!estimators.count(w)) estimators[w] = std::make_unique<controller::DeflectionEstimator>(controller::DeflectionEstimator::Load(w));
    }
  }

  std::vector<ordered_json> rows(mine.size());
  std::atomic<int> next{0}, done{0}, failed{0}, skipped{0};
  std::mutex progress_mutex;
  auto worker = [&] {
    for (int k = next++; k < static_cast<int>(mine.size()); k = next++) {
      const SweepCase& c = sweep.cases[mine[k]];
      const std::string dir = o.out_dir + "/" + c.id;
      const std::string yaml = ScenarioYaml(c.scenario);
      ordered_json row;
      const std::string summary_path = dir + "/summary.json";
      bool skip = false;
      if (fs::exists(summary_path)) {
        const auto old = ordered_json::parse(ReadAll(summary_path), nullptr, false);
        if (!old.is_discarded() && old.value("scenario_yaml", "") == yaml) {
          row = old;
          skip = true;
        }
      }
      if (!skip) {
        fs::create_directories(dir);
        WriteAtomic(dir + "/scenario.yaml", yaml);
        const auto& sc = c.scenario;
        const mjModel* m = models.at(model_key(sc)).get();
        const controller::DeflectionEstimator* e = nullptr;
        if (sc.run.controller.static_compensation) e = estimators.at(sc.weights_path.empty() ? DefaultWeightsPath() : sc.weights_path).get();
        RunResult r;
        try {
          r = RunLockstep(m, sc.run, e, dir + "/run.csv");
        } catch (const std::exception& ex) {
          r.ok = false;
          r.failure = ex.what();
        }
        row["case"] = c.id;
        ordered_json varied;
        for (const auto& [key, value] : c.varied) varied[key] = value;
        row["varied"] = varied;
        row["ok"] = r.ok;
        row["failure"] = r.ok ? ordered_json(nullptr) : ordered_json(r.failure);
        const double zf = r.ok ? FinalValue(r.time, r.tip_z, 5.0) : NAN;
        row["final_tip_z_m"] = std::isfinite(zf) ? ordered_json(zf) : ordered_json(nullptr);
        row["static_deflection_mm"] = std::isfinite(zf) ? ordered_json(-(zf - r.unloaded_tip_z) * 1000.0) : ordered_json(nullptr);
        if (r.ok && sc.run.impulse) {
          const auto f = FitDecay(r.time, r.tip_z, sc.run.impulse->time + sc.run.impulse->duration, zf);
          row["damping_ratio"] = std::isfinite(f.damping_ratio) ? ordered_json(f.damping_ratio) : ordered_json(nullptr);
          row["settling_time_s"] = f.settling_time_s;
        } else {
          row["damping_ratio"] = nullptr;
          row["settling_time_s"] = nullptr;
        }
        row["simulated_s"] = r.simulated_s;
        row["scenario_yaml"] = yaml;
        WriteAtomic(summary_path, row.dump(2) + "\n");  // last: marks the case complete
      } else {
        ++skipped;
      }
      if (!row["ok"].get<bool>()) ++failed;
      rows[k] = row;
      const int n = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        o.progress(n, failed, report.total);
      }
    }
  };
  const int jobs = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::thread> threads;
  for (int j = 0; j < std::min<int>(jobs, std::max<size_t>(1, mine.size())); ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  report.skipped = skipped;
  report.failed = failed;
  report.ran = report.total - report.skipped;
  for (auto& r : rows) {
    ordered_json shown = r;
    shown.erase("scenario_yaml");
    report.rows.push_back(shown);
  }
  WriteTables(report.rows, sweep.varied_keys, o.out_dir, report.summary_csv, report.summary_json);
  return report;
}

MergeReport MergeBatches(const std::vector<std::string>& dirs, const std::string& out_dir) {
  MergeReport m;
  std::map<std::string, ordered_json> rows;
  std::map<std::string, std::string> where;
  std::vector<std::string> keys;
  size_t total = 0;
  std::string sweep;
  for (const auto& d : dirs) {
    const auto manifest = ordered_json::parse(ReadAll(d + "/manifest.json"), nullptr, false);
    if (manifest.is_discarded()) throw ModelError(fmt::format("{}: no manifest.json (not a batch folder)", d));
    if (sweep.empty()) {
      sweep = manifest["sweep"].get<std::string>();
      total = manifest["cases"].get<size_t>();
      keys = manifest["varied"].get<std::vector<std::string>>();
    } else if (manifest["sweep"] != sweep || manifest["cases"].get<size_t>() != total) {
      throw ModelError(fmt::format("{}: holds sweep '{}' ({} cases), not '{}' ({} cases)", d,
                                   manifest["sweep"].get<std::string>(), manifest["cases"].get<size_t>(), sweep, total));
    }
    for (const auto& id : manifest["shard_cases"]) {
      const std::string c = id.get<std::string>();
      const auto row = ordered_json::parse(ReadAll(d + "/" + c + "/summary.json"), nullptr, false);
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
    if (rows.count(c)) m.rows.push_back(rows[c]); else m.missing.push_back(c);
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw ModelError(fmt::format("{}: cannot create the output folder: {}", out_dir, ec.message()));
  WriteTables(m.rows, keys, out_dir, m.summary_csv, m.summary_json);
  return m;
}

}  // namespace crane::sim
