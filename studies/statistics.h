// The statistics of a batch: per numeric metric of the rows (every key whose
// values are numbers; nulls skipped) the mean, min, 5th percentile, median,
// 95th percentile, max and how many rows had a value. Percentiles are type 7
// of Hyndman & Fan (R's default, numpy's "linear"): for n sorted values x_0..x_{n-1},
// h = (n - 1) p, x_floor(h) + (h - floor(h)) (x_floor(h)+1 - x_floor(h)).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace crane::studies {

// p in [0, 1] of values sorted ascending (at least one).
double Percentile(const std::vector<double>& sorted, double p);

struct Distribution {
  size_t count = 0;
  double mean = 0, min = 0, p5 = 0, median = 0, p95 = 0, max = 0;
};
// Of any non-empty list of finite values, in any order (the mean summed in the list's order).
Distribution Describe(std::vector<double> values);

// The numeric metrics of a batch's rows, in the order they first appear, each
// with its non-null values in row order. "case" and "varied" are not metrics;
// a key no row has a number for (damping_ratio of a sweep without impulses) is
// left out.
std::vector<std::pair<std::string, std::vector<double>>> MetricValues(const nlohmann::ordered_json& rows);

// {METRIC: {mean, min, p5, median, p95, max, count}} of MetricValues(rows):
// summary.json's "statistics", for a batch and for a merge alike.
nlohmann::ordered_json Statistics(const nlohmann::ordered_json& rows);

}  // namespace crane::studies
