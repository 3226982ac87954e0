// Off-screen rendering end to end: a short clip headless, checked with
// ffprobe and by decoding frames; plots; rendering leaves the simulation alone.
#include <gtest/gtest.h>

#include <array>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "renders/palette.h"
#include "renders/render_experiment.h"
#include "studies/experiments.h"
#include "tests/test_files.h"

namespace crane::renders {
namespace {

std::string Shell(const std::string& cmd) {
  std::string out;
  std::FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  while (p && std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  if (p) pclose(p);
  return out;
}

std::vector<unsigned char> DecodeFrame(const std::string& video, double t, int w, int h) {
  const std::string raw = video + ".frame.rgb";
  Shell("ffmpeg -y -loglevel error -ss " + std::to_string(t) + " -i '" + video +
        "' -frames:v 1 -f rawvideo -pix_fmt rgb24 '" + raw + "'");
  std::ifstream f(raw, std::ios::binary);
  std::vector<unsigned char> px(static_cast<size_t>(w) * h * 3);
  f.read(reinterpret_cast<char*>(px.data()), px.size());
  EXPECT_EQ(f.gcount(), static_cast<std::streamsize>(px.size()));
  return px;
}

double Variance(const std::vector<unsigned char>& px) {
  double s = 0, s2 = 0;
  for (unsigned char c : px) s += c, s2 += double(c) * c;
  const double n = px.size();
  return s2 / n - (s / n) * (s / n);
}

std::string ReadAll(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A box of image pixels, rows from the top: [x0, x1) x [y0, y1).
struct Box {
  int x0, y0, x1, y1;
  bool Contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

// The inset's viewport (GL, origin bottom left) as image rows from the top.
Box InsetBox(int w, int h) {
  const mjrRect r = InsetRect(w, h);
  return {r.left, h - r.bottom - r.height, r.left + r.width, h - r.bottom};
}

// A pixel of the colour's hue after lighting and H.264: saturated, not dark, within 20 degrees.
double Hue(double r, double g, double b) {
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), c = hi - lo;
  if (c <= 0) return 0.0;
  const double h = hi == r ? std::fmod((g - b) / c + 6.0, 6.0) : hi == g ? (b - r) / c + 2.0 : (r - g) / c + 4.0;
  return 60.0 * h;
}
bool HasHueOf(const unsigned char* p, const Colour& c) {
  const double hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
  if (hi < 80 || (hi - lo) < 0.55 * hi) return false;  // the background is black, the crane brown and grey
  const double d = std::abs(Hue(p[0], p[1], p[2]) - Hue(c.r, c.g, c.b));
  return std::min(d, 360.0 - d) < 20.0;
}
// The runs' colours are the palette's (renders/palette.h): the test reads the same definition.
bool IsGreen(const unsigned char* p) { return HasHueOf(p, PartColour(Part::kUnloaded)); }
bool IsMagenta(const unsigned char* p) { return HasHueOf(p, PartColour(Part::kCompensated)); }
bool IsCyan(const unsigned char* p) { return HasHueOf(p, PartColour(Part::kUncompensated)); }
bool IsRed(const unsigned char* p) { return HasHueOf(p, Colour{1.0f, 0.0f, 0.0f, "red"}); }
bool IsWhite(const unsigned char* p) { return p[0] > 235 && p[1] > 235 && p[2] > 235; }

// The live plots' viewports (their lines have the runs' colours), as image rows from the top.
bool InPlots(int w, int h, int x, int y) {
  for (const mjrRect r : {PlotRect(w, h), ZoomRect(w, h)})
    if (x >= r.left && x < r.left + r.width && y >= h - r.bottom - r.height && y < h - r.bottom) return true;
  return false;
}

struct Blob {
  double x = 0, y = 0;
  int n = 0;
};

// The centroid of the pixels in `box` of the colour `is`, where `where` allows.
template <typename Where = bool (*)(int, int)>
Blob Centroid(const std::vector<unsigned char>& px, int w, Box box, bool (*is)(const unsigned char*),
              Where where = [](int, int) { return true; }) {
  const int h = static_cast<int>(px.size() / 3 / w);
  Blob b;
  for (int y = std::max(0, box.y0); y < std::min(h, box.y1); ++y)
    for (int x = std::max(0, box.x0); x < std::min(w, box.x1); ++x)
      if (where(x, y) && is(&px[(static_cast<size_t>(y) * w + x) * 3])) b.x += x, b.y += y, ++b.n;
  if (b.n) b.x /= b.n, b.y /= b.n;
  return b;
}

using test::Dir;

class Render : public ::testing::Test {};

TEST_F(Render, ClipHasTheRequestedFormatAndShowsBothCranesApart) {
  RenderOptions o;
  o.experiment.name = "lab-path";
  o.experiment.duration_s = 36.0;  // the path, then 15.6 s of rest
  o.experiment.out_dir = Dir("render_clip");
  o.settings = {640, 480, 10.0, false};
  const auto r = RenderExperiment(o);
  ASSERT_TRUE(std::filesystem::exists(r.video));
  EXPECT_FALSE(std::filesystem::exists(r.video + ".tmp.mp4"));
  // ffprobe: resolution, frames, duration.
  const std::string probe = Shell("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                  "stream=width,height,nb_read_frames,pix_fmt,codec_name -show_entries format=duration "
                                  "-of default=noprint_wrappers=1 '" + r.video + "'");
  EXPECT_NE(probe.find("width=640"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=480"), std::string::npos) << probe;
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=361"), std::string::npos) << probe;  // frames 0..360 at 10 fps
  const auto at = probe.find("duration=");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(probe.substr(at + 9)), 36.1, 0.15) << probe;
  EXPECT_EQ(r.frames, 361);

  // Not blank, and after the payload settles the two tips are apart: the
  // uncompensated (cyan marker and trail) lower in the image than the
  // compensated (magenta). First in the full view (outside the inset), where
  // 57 mm is a few pixels; then in the inset, where it is to scale.
  const auto px = DecodeFrame(r.video, 35.0, 640, 480);  // the trails have shrunk to the resting tips
  EXPECT_GT(Variance(px), 200.0);
  const Box inset = InsetBox(640, 480);
  auto outside_inset = [&](int x, int y) { return !inset.Contains(x, y) && !InPlots(640, 480, x, y); };
  // The reference marker (green), then the two tips' markers around it.
  const auto green = Centroid(px, 640, {0, 0, 640, 300}, IsGreen, outside_inset);  // outside the inset and the plots
  ASSERT_GT(green.n, 5);
  const Box around{int(green.x) - 30, int(green.y) - 30, int(green.x) + 30, int(green.y) + 30};
  const auto magenta = Centroid(px, 640, around, IsMagenta, outside_inset);
  const auto cyan = Centroid(px, 640, around, IsCyan, outside_inset);
  ASSERT_GT(magenta.n, 3);
  ASSERT_GT(cyan.n, 3);
  std::printf(
      "[ figures  ] full view: reference at (%.1f, %.1f) px; compensated tip row %.1f, uncompensated %.1f "
      "(%.1f px apart)\n",
      green.x, green.y, magenta.y, cyan.y, std::hypot(cyan.x - magenta.x, cyan.y - magenta.y));
  EXPECT_GT(cyan.y - magenta.y, 1.5) << "the uncompensated tip should be drawn lower";

  // The inset: the same two tips at InsetPixelsPerMetre, at least 40 px apart
  // for the lab path's uncompensated against compensated run, and as far apart
  // as the two runs' tips are in metres times that scale.
  const auto magenta_in = Centroid(px, 640, inset, IsMagenta);
  const auto cyan_in = Centroid(px, 640, inset, IsCyan);
  ASSERT_GT(magenta_in.n, 20);
  ASSERT_GT(cyan_in.n, 20);
  const double apart = std::hypot(cyan_in.x - magenta_in.x, cyan_in.y - magenta_in.y);
  const auto& d = r.report.summary["static_deflection_mm"];
  const double expected = (d["uncompensated"].get<double>() - d["compensated"].get<double>()) / 1000.0 *
                          InsetPixelsPerMetre(640, 480);
  std::printf("[ figures  ] inset (%.0f px/m): compensated tip at (%.1f, %.1f) px, uncompensated (%.1f, %.1f): "
              "%.1f px apart (%.1f mm - %.1f mm at the run's end: %.1f px)\n",
              InsetPixelsPerMetre(640, 480), magenta_in.x, magenta_in.y, cyan_in.x, cyan_in.y, apart,
              d["uncompensated"].get<double>(), d["compensated"].get<double>(), expected);
  EXPECT_GE(apart, 40.0);
  EXPECT_NEAR(apart, expected, std::max(3.0, 0.1 * expected));
  EXPECT_GT(cyan_in.y - magenta_in.y, 0.9 * apart) << "the uncompensated tip should be below the compensated";
  // No MJCF tip site (a red disc, magnified) behind the markers.
  EXPECT_EQ(Centroid(px, 640, inset, IsRed).n, 0) << "the tip site is drawn in the close-up";

  // Plots exist, have the size asked for and are not blank.
  ASSERT_EQ(r.plots.size(), 4u);
  EXPECT_EQ(r.plots.back(), o.experiment.out_dir + "/lab-path_deflection.png");
  for (const auto& png : r.plots) {
    const std::string data = ReadAll(png);
    ASSERT_GT(data.size(), 5000u) << png;
    auto be32 = [&](int at) {
      return (unsigned(uint8_t(data[at])) << 24) | (unsigned(uint8_t(data[at + 1])) << 16) |
             (unsigned(uint8_t(data[at + 2])) << 8) | unsigned(uint8_t(data[at + 3]));
    };
    EXPECT_EQ(data.substr(1, 3), "PNG") << png;
    EXPECT_EQ(be32(16), 1000u) << png;
    EXPECT_EQ(be32(20), 600u) << png;
  }

  // Rendering does not change the simulation: the same CSVs as without it.
  studies::ExperimentOptions plain = o.experiment;
  plain.out_dir = Dir("render_plain");
  studies::RunExperiment(plain);
  for (const char* run : {"unloaded", "uncompensated", "compensated"}) {
    const std::string name = std::string("/lab-path_") + run + ".csv";
    EXPECT_TRUE(ReadAll(o.experiment.out_dir + name) == ReadAll(plain.out_dir + name)) << name;
  }
}

// Side by side: the uncompensated run left (cyan tip), the compensated right
// (magenta), the inset with both over them. A short clip: a few frames.
TEST_F(Render, SideBySideShowsEachRunInItsHalf) {
  RenderOptions o;
  o.experiment.name = "lab-path";
  o.experiment.duration_s = 2.0;
  o.experiment.out_dir = Dir("render_side");
  o.settings = {640, 480, 5.0, false, Layout::kSideBySide};
  o.plots = false;
  const auto r = RenderExperiment(o);
  EXPECT_EQ(r.frames, 11);
  const auto px = DecodeFrame(r.video, 1.0, 640, 480);
  const Box inset = InsetBox(640, 480);
  auto outside_inset = [&](int x, int y) { return !inset.Contains(x, y) && !InPlots(640, 480, x, y); };
  const Box left{0, 0, 320, 300}, right{320, 0, 640, 300};  // upper half, outside the plots
  EXPECT_GT(Centroid(px, 640, left, IsCyan, outside_inset).n, 3);
  EXPECT_EQ(Centroid(px, 640, left, IsMagenta, outside_inset).n, 0);
  EXPECT_GT(Centroid(px, 640, right, IsMagenta, outside_inset).n, 3);
  EXPECT_EQ(Centroid(px, 640, right, IsCyan, outside_inset).n, 0);
  EXPECT_GT(Centroid(px, 640, left, IsGreen, outside_inset).n, 3);
  EXPECT_GT(Centroid(px, 640, right, IsGreen, outside_inset).n, 3);
  EXPECT_GT(Centroid(px, 640, inset, IsMagenta).n, 20);
  EXPECT_GT(Centroid(px, 640, inset, IsCyan).n, 20);
}

// Without the close-up: the inset's white border and its magnified markers are gone, the full
// view's markers stay.
TEST_F(Render, WithoutTheCloseUpTheInsetIsNotDrawn) {
  RenderOptions o;
  o.experiment.name = "lab-path";
  o.experiment.duration_s = 2.0;
  o.experiment.out_dir = Dir("render_no_close_up");
  o.plots = false;
  int border[2] = {0, 0}, markers[2] = {0, 0};
  for (const bool close_up : {true, false}) {
    o.settings = {640, 480, 5.0, false};
    o.settings.close_up = close_up;
    const auto r = RenderExperiment(o);
    const auto px = DecodeFrame(r.video, 1.0, 640, 480);
    const Box inset = InsetBox(640, 480);
    const Box top_edge{inset.x0, inset.y0 - 2, inset.x1, inset.y0};  // the white border above the inset
    border[close_up] = Centroid(px, 640, top_edge, IsWhite).n;
    markers[close_up] = Centroid(px, 640, inset, IsMagenta).n;
    auto outside = [&](int x, int y) { return !inset.Contains(x, y) && !InPlots(640, 480, x, y); };
    EXPECT_GT(Centroid(px, 640, {0, 0, 640, 300}, IsMagenta, outside).n, 3)
        << "the full view's marker, close-up " << close_up;
  }
  EXPECT_GT(border[1], 200);
  EXPECT_EQ(border[0], 0);
  EXPECT_GT(markers[1], 20);
  EXPECT_EQ(markers[0], 0);
}

TEST(RenderLayout, ParsesItsNamesAndNamesTheOptionOtherwise) {
  EXPECT_EQ(ParseLayout("ghost"), Layout::kGhost);
  EXPECT_EQ(ParseLayout("side-by-side"), Layout::kSideBySide);
  try {
    ParseLayout("split");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--layout split"), std::string::npos) << e.what();
  }
}

TEST_F(Render, SizeIsCheckedAgainstTheModelsOffscreenBuffer) {
  RenderOptions o;
  o.experiment.name = "impulse";
  o.experiment.out_dir = Dir("render_size");
  o.settings.width = 4000;
  o.settings.height = 480;
  try {
    RenderExperiment(o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("offscreen buffer 1920x1080"), std::string::npos) << e.what();
  }
  o.settings.width = 641;
  EXPECT_THROW(RenderExperiment(o), InputError);
}

}  // namespace
}  // namespace crane::renders
