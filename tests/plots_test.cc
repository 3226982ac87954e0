// The plots' rules without rendering a run: round ticks, one palette in every
// script, no plot of a constant metric, gnuplot's warnings caught.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "renders/gl_context.h"
#include "renders/palette.h"
#include "renders/plots.h"
#include "renders/ticks.h"
#include "studies/lockstep.h"
#include "tests/test_files.h"

namespace crane::renders {
namespace {

using test::Dir;

// A run's CSV as the plots read it: time in column 1, tip z in column 12.
std::string WriteRun(const std::string& dir, const std::string& name, double z0, double dz) {
  const std::string path = dir + "/" + name + ".csv";
  std::ofstream f(path);
  f << "time_s,c2,c3,c4,c5,c6,c7,c8,c9,c10,tip_x_m,tip_z_m\n";
  for (int k = 0; k <= 1000; ++k) f << k * 0.01 << ",0,0,0,0,0,0,0,0,0,6," << z0 + dz * k / 1000.0 << "\n";
  return path;
}

TEST(Ticks, AreOneTwoOrFiveTimesAPowerOfTenOnRoundBounds) {
  // The live plot's old axes: -131..28 mm read "1e+02 / -50 / -2e+02", 0..35 s read "0 9 18 26 35".
  Ticks t = RoundTicks(-131.0, 28.0, 4);
  EXPECT_DOUBLE_EQ(t.step, 50.0);
  EXPECT_DOUBLE_EQ(t.lo, -150.0);
  EXPECT_DOUBLE_EQ(t.hi, 50.0);
  EXPECT_EQ(t.Intervals(), 4);
  EXPECT_EQ(t.Decimals(), 0);
  t = RoundTicks(0.0, 35.0, 5);
  EXPECT_DOUBLE_EQ(t.step, 10.0);
  EXPECT_DOUBLE_EQ(t.hi, 40.0);
  t = RoundTicks(-0.6, 0.6, 4);  // a residual of 0.6 mm
  EXPECT_DOUBLE_EQ(t.step, 0.5);
  EXPECT_DOUBLE_EQ(t.lo, -1.0);
  EXPECT_DOUBLE_EQ(t.hi, 1.0);
  EXPECT_EQ(t.Decimals(), 1);
  t = RoundTicks(0.0, 0.07, 5);
  EXPECT_NEAR(t.step, 0.02, 1e-15);
  EXPECT_EQ(t.Decimals(), 2);
  // A bound on a tick stays; the step is the smallest that fits.
  t = RoundTicks(0.0, 10.0, 5);
  EXPECT_DOUBLE_EQ(t.step, 2.0);
  EXPECT_DOUBLE_EQ(t.hi, 10.0);
  // Counts: whole numbers however few.
  t = RoundTicks(0.0, 1.35 * 3, 5, 1.0);
  EXPECT_DOUBLE_EQ(t.step, 1.0);
  EXPECT_DOUBLE_EQ(t.hi, 5.0);
  t = RoundTicks(0.0, 1.35 * 40, 5, 1.0);
  EXPECT_DOUBLE_EQ(t.step, 20.0);
  // One value: a range about it.
  t = RoundTicks(5.0, 5.0, 4);
  EXPECT_LT(t.lo, 5.0);
  EXPECT_GT(t.hi, 5.0);
  for (const double lo : {-7.3, 0.0, 0.013, 123.0})
    for (const double span : {0.004, 1.0, 37.0, 9000.0}) {
      const Ticks r = RoundTicks(lo, lo + span, 5);
      const double m = r.step / std::pow(10.0, std::floor(std::log10(r.step) + 1e-9));
      EXPECT_TRUE(std::abs(m - 1) < 1e-9 || std::abs(m - 2) < 1e-9 || std::abs(m - 5) < 1e-9) << r.step;
      EXPECT_LE(r.lo, lo + 1e-9 * r.step);  // a bound on a tick to a float's last bits stays
      EXPECT_GE(r.hi, lo + span - 1e-9 * r.step);
      EXPECT_LE(r.Intervals(), 5);
      EXPECT_NEAR(r.lo / r.step, std::round(r.lo / r.step), 1e-6);
    }
}

// What MuJoCo 3.17's mjr_figure draws a y range as (measured: mjvFigure.yaxisdata after mjr_figure):
// whole multiples of the power of ten below its span. FigureYTicks' range is one it keeps.
TEST(Ticks, TheLivePlotsYRangeIsOneMjrFigureKeeps) {
  auto drawn = [](double lo, double hi) {
    const double u = std::pow(10.0, std::floor(std::log10(hi - lo) + 1e-9));
    return std::make_pair(std::floor(lo / u + 1e-9) * u, std::ceil(hi / u - 1e-9) * u);
  };
  EXPECT_EQ(drawn(-150, 50), std::make_pair(-200.0, 100.0));  // as measured
  EXPECT_EQ(drawn(-1.5, 0.5), std::make_pair(-2.0, 1.0));
  EXPECT_EQ(drawn(-2, 2), std::make_pair(-2.0, 2.0));
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{{-131.9, 28.2}, {-1.3, 1.3}, {-0.5, 0.5},
                                                                      {-7.2, 7.2}, {0.0, 0.07}, {-56.9, 0.3}}) {
    const Ticks t = FigureYTicks(lo, hi);
    EXPECT_EQ(drawn(t.lo, t.hi), std::make_pair(t.lo, t.hi)) << lo << ", " << hi;
    EXPECT_LE(t.lo, lo);
    EXPECT_GE(t.hi, hi);
    EXPECT_LE(t.Intervals(), 4);
    EXPECT_NEAR(t.lo / t.step, std::round(t.lo / t.step), 1e-9);
  }
  const Ticks lab = FigureYTicks(-131.9, 28.2);  // the lab path's: -200, -100, 0, 100
  EXPECT_DOUBLE_EQ(lab.lo, -200.0);
  EXPECT_DOUBLE_EQ(lab.hi, 100.0);
  EXPECT_DOUBLE_EQ(lab.step, 100.0);
}

TEST(Palette, EachPartHasOneNameAndOneColour) {
  EXPECT_STREQ(PartName(Part::kUnloaded), "unloaded");
  EXPECT_STREQ(PartName(Part::kUncompensated), "uncompensated");
  EXPECT_STREQ(PartName(Part::kCompensated), "compensated");
  EXPECT_NE(PartColour(Part::kUnloaded).Hex(), PartColour(Part::kUncompensated).Hex());
  EXPECT_NE(PartColour(Part::kUncompensated).Hex(), PartColour(Part::kCompensated).Hex());
  EXPECT_NE(PartColour(Part::kUnloaded).Hex(), PartColour(Part::kCompensated).Hex());
  EXPECT_EQ((Colour{1.0f, 0.5f, 0.0f, "x"}.Hex()), "#ff8000");
  EXPECT_EQ(PartOf(0.0, true, true), Part::kUnloaded);
  EXPECT_EQ(PartOf(581.0, false, false), Part::kUncompensated);
  EXPECT_EQ(PartOf(581.0, false, true), Part::kCompensated);
  EXPECT_EQ(RunLabel(Part::kUncompensated, "payload-paper"), "uncompensated (paper)");
}

// The runs' names (studies::RunPartName: the CSVs, the summary) are the palette's parts, the rule
// renders::PartOf applies to a summary's runs: one name per run wherever a reader meets it.
TEST(Palette, TheRunsNamesAreTheirParts) {
  for (double payload : {0.0, 581.0}) {
    for (bool st : {false, true}) {
      for (bool dyn : {false, true}) {
        for (const char* name : {"mine", "mine-paper"}) {
          crane::scenario::RunSpec spec;
          spec.name = name;
          spec.payload_kg = payload;
          spec.controller.static_compensation = st;
          spec.controller.dynamic_compensation = dyn;
          const std::string part = PartName(PartOf(payload, st, dyn));
          const std::string paper = PaperConfiguration(name) ? "-paper" : "";
          EXPECT_EQ(crane::studies::RunPartName(spec), part + paper) << payload << st << dyn << name;
          if (payload > 0.0) {
            EXPECT_EQ(crane::studies::UnloadedReference(spec).name, "unloaded" + paper);
            EXPECT_EQ(crane::studies::UncompensatedReference(spec).name, "uncompensated" + paper);
          }
        }
      }
    }
  }
}

// The lab path's six runs as its summary lists them: each named and coloured by its part in every
// script, the paper's configuration dashed, and "payload" nowhere a reader sees.
TEST(Palette, ThePlotsNameAndColourEachRunByItsPart) {
  const std::string d = Dir("plots_palette");
  nlohmann::ordered_json summary = {{"runs", nlohmann::ordered_json::array()}};
  const struct {
    const char* name;
    double payload, dz;
    bool compensated;
  } runs[] = {{"no-payload", 0, 0, false},        {"payload", 581, -0.057, false},
              {"compensated", 581, -0.0005, true}, {"no-payload-paper", 0, 0, false},
              {"payload-paper", 581, -0.055, false}, {"compensated-paper", 581, 0.021, true}};
  for (const auto& r : runs) {
    summary["runs"].push_back({{"name", r.name}, {"payload_kg", r.payload}, {"static_compensation", r.compensated},
                               {"dynamic_compensation", r.compensated}, {"csv", WriteRun(d, r.name, 3.2 + r.dz, 0.0)}});
  }
  summary["runs"][2]["motion_max_z_mm"] = 7.2;
  const auto plot_runs = PlotRunsOf(summary);
  ASSERT_EQ(plot_runs.size(), 6u);
  const std::vector<std::string> labels = {"unloaded", "uncompensated", "compensated", "unloaded (paper)",
                                           "uncompensated (paper)", "compensated (paper)"};
  for (size_t i = 0; i < 6; ++i) EXPECT_EQ(plot_runs[i].label, labels[i]);
  const std::string lines = RunLines(plot_runs, "1:12");
  const std::string deflection = DeflectionScript("lab-path", plot_runs);
  for (const std::string& script : {lines, deflection}) {
    EXPECT_EQ(script.find("title 'payload"), std::string::npos) << script;
    for (const Part p : {Part::kUncompensated, Part::kCompensated}) {
      const std::string hex = PartColour(p).Hex(), ours = "lc rgb '" + hex + "' title '" + PartName(p);
      const size_t at = script.find(ours);
      ASSERT_NE(at, std::string::npos) << PartName(p) << ":\n" << script;
      EXPECT_TRUE(script[at + ours.size()] == '\'' || script.compare(at + ours.size(), 5, " (dz ") == 0) << PartName(p);
      EXPECT_NE(script.find("lc rgb '" + hex + "' dt 2 title '" + PartName(p) + " (paper)"), std::string::npos)
          << PartName(p);
    }
  }
  EXPECT_NE(lines.find("lc rgb '" + PartColour(Part::kUnloaded).Hex() + "' title 'unloaded'"), std::string::npos);
  // The deflection plot does not draw the references (they are its zero); its key has the mean dz.
  EXPECT_EQ(deflection.find("title 'unloaded"), std::string::npos);
  EXPECT_NE(deflection.find("title 'compensated (dz -0.50 mm, mean of the last 5 s; motion max |dz| 7.2 mm; vs "
                            "unloaded)'"),
            std::string::npos)
      << deflection;
  EXPECT_NE(deflection.find("the unloaded or the unloaded (paper) run''s tip z"), std::string::npos);
}

TEST(Plots, HistogramsCountInWholeNumbersAndRoundTheirNumbers) {
  const std::string s = HistogramScript("four", "settling_time_s", {21.5031, 22.9, 23.4, 24.6001});
  EXPECT_NE(s.find("set ytics 1\n"), std::string::npos) << s;  // 4 cases: 0, 1, 2, ...
  EXPECT_NE(s.find("set format y '%.0f'"), std::string::npos) << s;
  EXPECT_NE(s.find("(4 values; mean 23.10)"), std::string::npos) << s;
  EXPECT_NE(s.find("set xlabel 'settling_time_s [s]'"), std::string::npos) << s;
  EXPECT_EQ(MetricAxisLabel("static_deflection_mm"), "static_deflection_mm [mm]");
  EXPECT_EQ(MetricAxisLabel("ringing_omega_rad_s"), "ringing_omega_rad_s [rad/s]");
  EXPECT_EQ(MetricAxisLabel("reduction_pct"), "reduction_pct [%]");
  EXPECT_EQ(MetricAxisLabel("damping_ratio"), "damping_ratio [-]");
  // A sweep key's unit is the key table's (scenario/keys.h).
  EXPECT_EQ(KeyAxisLabel("payload"), "payload [kg]");
  EXPECT_EQ(KeyAxisLabel("controller.k_pl"), "controller.k_pl [1/bar]");
  EXPECT_EQ(KeyAxisLabel("controller.dynamic_compensation"), "controller.dynamic_compensation");
  EXPECT_EQ(KeyAxisLabel("no.such.key"), "no.such.key");
  EXPECT_EQ(DecimalsFor({23.1258, 1.0}), 2);
  EXPECT_EQ(DecimalsFor({0.001234}), 6);
  EXPECT_EQ(DecimalsFor({56000.0}), 0);
}

TEST(Plots, AConstantMetricIsSaidAndNotDrawn) {
  const std::string d = Dir("plots_constant");
  const PlotSet hist = WriteDistributionPlots("s", {{"simulated_s", {40, 40, 40, 40}}, {"x_mm", {1, 2, 3, 4}}}, d);
  EXPECT_EQ(hist.written, std::vector<std::string>{d + "/distribution_x_mm.png"});
  ASSERT_EQ(hist.not_drawn.size(), 1u);
  EXPECT_EQ(hist.not_drawn[0], "simulated_s is 40.00 in all 4 cases: no " + d + "/distribution_simulated_s.png");
  EXPECT_FALSE(std::filesystem::exists(d + "/distribution_simulated_s.png"));
  EXPECT_TRUE(std::filesystem::exists(d + "/distribution_x_mm.png"));
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (int i = 0; i < 3; ++i) {
    rows.push_back({{"case", i}, {"varied", {{"payload", std::to_string(400 + 100 * i)}}}, {"simulated_s", 40},
                    {"x_mm", i * 1.5}});
  }
  const PlotSet sweep = WriteSweepPlots("s", rows, d);
  EXPECT_EQ(sweep.written, std::vector<std::string>{d + "/sweep_x_mm.png"});
  ASSERT_EQ(sweep.not_drawn.size(), 1u);
  EXPECT_NE(sweep.not_drawn[0].find("simulated_s is 40.00 in all 3 cases: no"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(d + "/sweep_simulated_s.png"));
}

TEST(Plots, GnuplotsWarningsAreCaughtAsAnErrorNamingThePng) {
  const std::string d = Dir("plots_warning"), png = d + "/empty.png";
  ::testing::internal::CaptureStderr();
  try {
    Gnuplot("set terminal pngcairo\nplot 1\n", png);  // a constant: gnuplot widens the range and warns
    ADD_FAILURE() << "a warning passed";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot warned drawing " + png), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("empty y range"), std::string::npos) << e.what();
  }
  try {
    Gnuplot("set terminal pngcairo\nplot no_such_function(x)\n", png);
    ADD_FAILURE() << "an error passed";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot failed drawing " + png), std::string::npos) << e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "gnuplot spoke to the terminal";
  EXPECT_FALSE(std::filesystem::exists(png));
  EXPECT_FALSE(std::filesystem::exists(png + ".tmp"));
  Gnuplot("set terminal pngcairo\nplot x\n", png);  // a clean script draws
  EXPECT_TRUE(std::filesystem::exists(png));
}

}  // namespace
}  // namespace crane::renders
