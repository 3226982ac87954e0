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

#include "renders/render_experiment.h"
#include "studies/paper_experiments.h"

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

class Render : public ::testing::Test {
 protected:
  static std::string Dir(const std::string& name) {
    const auto d = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d.string();
  }
};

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
  // compensated (magenta).
  const auto px = DecodeFrame(r.video, 35.0, 640, 480);  // the trails have shrunk to the resting tips
  EXPECT_GT(Variance(px), 200.0);
  // The reference marker (green), then the two tips' markers around it.
  double gx = 0, gy = 0;
  int green = 0;
  for (int y = 0; y < 300; ++y)  // above the plot
    for (int x = 0; x < 640; ++x) {
      const unsigned char* p = &px[(y * 640 + x) * 3];
      if (p[1] > 170 && p[0] < 110 && p[2] < 110) gx += x, gy += y, ++green;
    }
  ASSERT_GT(green, 5);
  gx /= green, gy /= green;
  double magenta_y = 0, cyan_y = 0;
  int magenta = 0, cyan = 0;
  for (int y = std::max(0, int(gy) - 30); y < std::min(300, int(gy) + 30); ++y)
    for (int x = std::max(0, int(gx) - 30); x < std::min(640, int(gx) + 30); ++x) {
      const unsigned char* p = &px[(y * 640 + x) * 3];
      if (p[0] > 170 && p[1] < 100 && p[2] > 170) magenta_y += y, ++magenta;
      if (p[0] < 100 && p[1] > 170 && p[2] > 170) cyan_y += y, ++cyan;
    }
  ASSERT_GT(magenta, 3);
  ASSERT_GT(cyan, 3);
  std::printf("[ figures  ] reference at (%.1f, %.1f) px; compensated tip row %.1f, uncompensated %.1f\n", gx, gy,
              magenta_y / magenta, cyan_y / cyan);
  EXPECT_GT(cyan_y / cyan - magenta_y / magenta, 1.5) << "the uncompensated tip should be drawn lower";

  // Plots exist, have the size asked for and are not blank.
  ASSERT_EQ(r.plots.size(), 3u);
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
  for (const char* run : {"no-payload", "payload", "compensated"}) {
    const std::string name = std::string("/lab-path_") + run + ".csv";
    EXPECT_TRUE(ReadAll(o.experiment.out_dir + name) == ReadAll(plain.out_dir + name)) << name;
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
  } catch (const sim::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("offscreen buffer 1920x1080"), std::string::npos) << e.what();
  }
  o.settings.width = 641;
  EXPECT_THROW(RenderExperiment(o), sim::ModelError);
}

}  // namespace
}  // namespace crane::renders
