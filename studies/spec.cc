#include "studies/spec.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "core/number.h"
#include "scenario/scenario.h"

namespace crane::studies {
namespace {

[[noreturn]] void Fail(const std::string& file, const YAML::Node& at, const std::string& key, const std::string& what) {
  throw InputError(fmt::format("{}:{}: {}: {}", file, scenario::LineOf(at), key, what), key);
}

std::string Names() {
  std::string s;
  for (const auto& m : RowMetrics()) s += (s.empty() ? "" : ", ") + m;
  return s;
}

metrics::Verdict VerdictOf(const std::string& file, const YAML::Node& v) {
  metrics::Verdict out;
  if (!v.IsScalar() || !metrics::ParseVerdict(v.Scalar(), out)) {
    Fail(file, v, "spec.verdict",
         fmt::format("'{}' is not a verdict (settled, limit_cycle, diverged, not_settled, faulted)",
                     v.IsScalar() ? v.Scalar() : "a map"));
  }
  return out;
}

}  // namespace

const std::vector<std::string>& RowMetrics() {
  static const std::vector<std::string> m{
      "final_tip_z_m",       "final_tip_range_mm",   "static_deflection_mm",     "reduction_pct",
      "motion_max_z_mm",     "motion_rms_z_mm",      "motion_max_x_mm",          "motion_rms_x_mm",
      "damping_ratio",       "uncompensated_damping_ratio", "damping_gain",      "damping_gain_lower_bound",
      "settling_time_s",     "ringing_omega_rad_s",  "bandpass_omega_rad_s",     "stiffness_scale",
      "stiffness_ratio",     "limit_cycle_amplitude_mm",
      "limit_cycle_period_s", "simulated_s"};
  return m;
}

Spec ParseSpec(const std::string& file, const YAML::Node& n) {
  Spec s;
  s.explicit_spec = true;
  if (!n.IsMap() || n.size() == 0) Fail(file, n, "spec", "expected a mapping of metric -> {min, max}, and verdict");
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) Fail(file, kv.first, "spec", "a key must be a metric's name");
    const std::string key = kv.first.Scalar();
    if (key == "verdict") {
      s.verdicts.clear();
      if (kv.second.IsSequence()) {
        if (kv.second.size() == 0) Fail(file, kv.second, "spec.verdict", "an empty list");
        for (const auto& v : kv.second) s.verdicts.push_back(VerdictOf(file, v));
      } else {
        s.verdicts.push_back(VerdictOf(file, kv.second));
      }
      continue;
    }
    const auto& names = RowMetrics();
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      Fail(file, kv.first, "spec." + key, fmt::format("unknown metric (verdict, {})", Names()));
    }
    if (std::any_of(s.bounds.begin(), s.bounds.end(), [&](const SpecBound& b) { return b.metric == key; })) {
      Fail(file, kv.first, "spec." + key, "given twice");
    }
    if (!kv.second.IsMap() || kv.second.size() == 0) {
      Fail(file, kv.second, "spec." + key, "expected {min: X, max: Y} and/or a statistic's {p95: {max: Y}}");
    }
    // {min, max} of every case, beside {min, max} of the batch's statistics ({p95: {max: Y}}).
    auto is_statistic = [](const std::string& k) { return k == "p5" || k == "median" || k == "p95" || k == "mean"; };
    // min and max of `n` (the metric's own map: its statistics' keys are skipped).
    auto bound = [&](const YAML::Node& n, const std::string& path, std::optional<double>& lo, std::optional<double>& hi,
                     bool per_case) {
      if (!n.IsMap() || n.size() == 0) Fail(file, n, path, "expected {min: X, max: Y}");
      for (const auto& mm : n) {
        const std::string k = mm.first.IsScalar() ? mm.first.Scalar() : "";
        if (per_case && is_statistic(k)) continue;
        if (k != "min" && k != "max") {
          Fail(file, mm.first, path + "." + k,
               per_case ? "unknown key (min, max, or a statistic: p5, median, p95, mean)" : "unknown key (min, max)");
        }
        const auto d = mm.second.IsScalar() ? ParseNumber(mm.second.Scalar()) : std::nullopt;  // core/number.h
        if (!d) Fail(file, mm.second, path + "." + k, "expected a number");
        (k == "min" ? lo : hi) = *d;
      }
      if (lo && hi && *lo > *hi) Fail(file, n, path, "min is above max");
    };
    SpecBound b;
    b.metric = key;
    bound(kv.second, "spec." + key, b.min, b.max, true);
    if (b.min || b.max) s.bounds.push_back(b);
    for (const auto& mm : kv.second) {
      const std::string k = mm.first.Scalar();
      if (!is_statistic(k)) continue;
      SpecStatisticBound st{key, k, std::nullopt, std::nullopt};
      bound(mm.second, "spec." + key + "." + k, st.min, st.max, false);
      s.statistics.push_back(st);
    }
  }
  return s;
}

std::vector<std::string> CheckSpecStatistics(const Spec& spec, const nlohmann::ordered_json& statistics) {
  std::vector<std::string> out;
  for (const auto& b : spec.statistics) {
    const auto* m = statistics.contains(b.metric) ? &statistics[b.metric] : nullptr;
    if (!m || !m->contains(b.statistic) || !(*m)[b.statistic].is_number()) {
      out.push_back(fmt::format("{} of {}: no value (no case has a number)", b.statistic, b.metric));
      continue;
    }
    const double d = (*m)[b.statistic].get<double>();
    if (b.min && d < *b.min) out.push_back(fmt::format("{} of {} {:.6g} < {:.6g}", b.statistic, b.metric, d, *b.min));
    if (b.max && d > *b.max) out.push_back(fmt::format("{} of {} {:.6g} > {:.6g}", b.statistic, b.metric, d, *b.max));
  }
  return out;
}

std::string CheckSpec(const Spec& spec, const nlohmann::ordered_json& row) {
  std::vector<std::string> out;
  const std::string verdict = row.value("verdict", std::string("faulted"));
  metrics::Verdict v = metrics::Verdict::kFaulted;
  metrics::ParseVerdict(verdict, v);
  if (std::find(spec.verdicts.begin(), spec.verdicts.end(), v) == spec.verdicts.end()) {
    out.push_back(fmt::format("verdict {} ({})", verdict, row.value("verdict_reason", std::string())));
  }
  for (const auto& b : spec.bounds) {
    const auto& x = row.contains(b.metric) ? row[b.metric] : nlohmann::ordered_json(nullptr);
    if (!x.is_number()) {
      std::string why = "no value";
      if (row.contains("null_reasons") && row["null_reasons"].contains(b.metric)) {
        why = row["null_reasons"][b.metric].get<std::string>();
      }
      out.push_back(fmt::format("{} is null ({})", b.metric, why));
      continue;
    }
    const double d = x.get<double>();
    if (b.min && d < *b.min) out.push_back(fmt::format("{} {:.6g} < {:.6g}", b.metric, d, *b.min));
    if (b.max && d > *b.max) out.push_back(fmt::format("{} {:.6g} > {:.6g}", b.metric, d, *b.max));
  }
  std::string s;
  for (const auto& o : out) s += (s.empty() ? "" : "; ") + o;
  return s;
}

nlohmann::ordered_json SpecJson(const Spec& spec) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& b : spec.bounds) {
    nlohmann::ordered_json m = nlohmann::ordered_json::object();
    if (b.min) m["min"] = *b.min;
    if (b.max) m["max"] = *b.max;
    j[b.metric] = m;
  }
  for (const auto& b : spec.statistics) {
    nlohmann::ordered_json m = nlohmann::ordered_json::object();
    if (b.min) m["min"] = *b.min;
    if (b.max) m["max"] = *b.max;
    j[b.metric][b.statistic] = m;
  }
  nlohmann::ordered_json v = nlohmann::ordered_json::array();
  for (auto x : spec.verdicts) v.push_back(metrics::VerdictName(x));
  j["verdict"] = v;
  j["given"] = spec.explicit_spec;
  return j;
}

Spec SpecFromJson(const nlohmann::ordered_json& j) {
  Spec s;
  if (!j.is_object()) return s;
  s.explicit_spec = j.value("given", false);
  if (j.contains("verdict") && j["verdict"].is_array()) {
    s.verdicts.clear();
    for (const auto& v : j["verdict"]) {
      metrics::Verdict x;
      if (v.is_string() && metrics::ParseVerdict(v.get<std::string>(), x)) s.verdicts.push_back(x);
    }
  }
  auto number = [](const nlohmann::ordered_json& m, const char* k) {
    return m.contains(k) && m[k].is_number() ? std::optional<double>(m[k].get<double>()) : std::nullopt;
  };
  for (const auto& [metric, m] : j.items()) {
    if (metric == "verdict" || metric == "given" || !m.is_object()) continue;
    if (m.contains("min") || m.contains("max")) s.bounds.push_back({metric, number(m, "min"), number(m, "max")});
    for (const char* st : {"p5", "median", "p95", "mean"})
      if (m.contains(st)) s.statistics.push_back({metric, st, number(m[st], "min"), number(m[st], "max")});
  }
  return s;
}

}  // namespace crane::studies
