// crane render: an experiment's runs recorded at the video's frame times,
// the comparison video encoded, and the plots drawn.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "renders/comparison_renderer.h"
#include "studies/experiments.h"

namespace crane::renders {

struct RenderOptions {
  studies::ExperimentOptions experiment;  // out_dir: where CSVs, summary and plots go
  std::string video;                  // "" : <out_dir>/<experiment>.mp4
  RenderSettings settings;
  bool plots = true;
  std::function<void(int done, int total)> progress;
};

struct RenderResult {
  studies::ExperimentReport report;
  std::string video;
  std::vector<std::string> plots;
  int frames = 0;
  double render_wall_s = 0.0;  // rendering and encoding only
};

// Checks the size against the model's offscreen buffer and that ffmpeg and
// gnuplot are there before anything runs; throws RenderError or InputError.
RenderResult RenderExperiment(const RenderOptions& o);

}  // namespace crane::renders
