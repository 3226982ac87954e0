#include "studies/statistics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crane::studies {

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("Percentile of no values");
  if (!(p >= 0 && p <= 1)) throw std::invalid_argument("Percentile: p outside [0, 1]");
  const double h = (static_cast<double>(sorted.size()) - 1) * p;
  const size_t lo = static_cast<size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

Distribution Describe(std::vector<double> values) {
  if (values.empty()) throw std::invalid_argument("Describe of no values");
  Distribution d;
  d.count = values.size();
  double sum = 0;
  for (double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  std::sort(values.begin(), values.end());
  d.min = values.front();
  d.max = values.back();
  d.p5 = Percentile(values, 0.05);
  d.median = Percentile(values, 0.5);
  d.p95 = Percentile(values, 0.95);
  return d;
}

std::vector<std::pair<std::string, std::vector<double>>> MetricValues(const nlohmann::ordered_json& rows) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  for (const auto& row : rows) {
    if (!row.is_object()) continue;
    for (const auto& [key, v] : row.items()) {
      if (key == "case" || key == "varied" || !v.is_number()) continue;  // is_number: not a bool, not null
      auto it = std::find_if(out.begin(), out.end(), [&](const auto& m) { return m.first == key; });
      if (it == out.end()) it = out.insert(out.end(), {key, {}});
      const double x = v.get<double>();
      if (std::isfinite(x)) it->second.push_back(x);
    }
  }
  return out;
}

nlohmann::ordered_json Statistics(const nlohmann::ordered_json& rows) {
  nlohmann::ordered_json s = nlohmann::ordered_json::object();
  for (const auto& [metric, values] : MetricValues(rows)) {
    if (values.empty()) continue;
    const Distribution d = Describe(values);
    s[metric] = {{"mean", d.mean}, {"min", d.min}, {"p5", d.p5}, {"median", d.median},
                 {"p95", d.p95},   {"max", d.max}, {"count", d.count}};
  }
  return s;
}

}  // namespace crane::studies
