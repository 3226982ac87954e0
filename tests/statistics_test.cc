// A batch's statistics: type 7 percentiles and the summary of rows, by hand.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "studies/statistics.h"

namespace crane::studies {
namespace {

// Type 7 percentiles (R's default, numpy's linear), by hand: for n sorted values h = (n - 1) p,
// x[floor h] + frac(h) (x[floor h + 1] - x[floor h]).
TEST(Statistics, PercentilesAreType7AndTheSummaryIsOfKnownData) {
  const std::vector<double> ten = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.05), 1.45);   // h = 0.45
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.5), 5.5);     // h = 4.5
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.95), 9.55);   // h = 8.55
  EXPECT_DOUBLE_EQ(Percentile(ten, 0.0), 1);
  EXPECT_DOUBLE_EQ(Percentile(ten, 1.0), 10);
  EXPECT_DOUBLE_EQ(Percentile({4}, 0.95), 4);
  EXPECT_THROW(Percentile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(Percentile(ten, 1.5), std::invalid_argument);
  // Unsorted: 3, 1, 2, 10 sorts to 1, 2, 3, 10; p5 h = 0.15: 1.15; median h = 1.5: 2.5; p95 h = 2.85: 3 + 0.85 * 7.
  const Distribution d = Describe({3, 1, 2, 10});
  EXPECT_EQ(d.count, 4u);
  EXPECT_DOUBLE_EQ(d.mean, 4);
  EXPECT_DOUBLE_EQ(d.min, 1);
  EXPECT_DOUBLE_EQ(d.p5, 1.15);
  EXPECT_DOUBLE_EQ(d.median, 2.5);
  EXPECT_DOUBLE_EQ(d.p95, 8.95);
  EXPECT_DOUBLE_EQ(d.max, 10);
  // Rows: numbers are metrics, nulls skipped and counted out; bools, strings, the case and its varied values are not.
  const auto rows = nlohmann::ordered_json::parse(R"([
    {"case": "case-0000", "varied": {"payload": "300"}, "ok": true, "failure": null, "x": 3, "y": null, "z": -1.5},
    {"case": "case-0001", "varied": {"payload": "400"}, "ok": false, "failure": "diverged",
     "x": 1, "y": null, "z": null},
    {"case": "case-0002", "varied": {"payload": "500"}, "ok": true, "failure": null, "x": 2, "y": null, "z": 0.5}])");
  const auto st = Statistics(rows);
  ASSERT_EQ(st.size(), 2u) << st.dump();
  EXPECT_EQ(st.begin().key(), "x");  // in the rows' order
  EXPECT_EQ(st["x"]["count"], 3);
  EXPECT_DOUBLE_EQ(st["x"]["mean"].get<double>(), 2);
  EXPECT_DOUBLE_EQ(st["x"]["p5"].get<double>(), 1.1);    // 1, 2, 3: h = 0.1
  EXPECT_DOUBLE_EQ(st["x"]["p95"].get<double>(), 2.9);   // h = 1.9
  EXPECT_DOUBLE_EQ(st["x"]["median"].get<double>(), 2);
  EXPECT_EQ(st["z"]["count"], 2);
  EXPECT_DOUBLE_EQ(st["z"]["mean"].get<double>(), -0.5);
  EXPECT_DOUBLE_EQ(st["z"]["p95"].get<double>(), 0.4);   // -1.5, 0.5: h = 0.95
  EXPECT_DOUBLE_EQ(st["z"]["min"].get<double>(), -1.5);
  EXPECT_DOUBLE_EQ(st["z"]["max"].get<double>(), 0.5);
  EXPECT_EQ(std::vector<std::string>({"mean", "min", "p5", "median", "p95", "max", "count"}), [&] {
    std::vector<std::string> k;
    for (const auto& [key, v] : st["x"].items()) k.push_back(key);
    return k;
  }());
  EXPECT_TRUE(Statistics(nlohmann::ordered_json::array()).empty());
}

}  // namespace
}  // namespace crane::studies
