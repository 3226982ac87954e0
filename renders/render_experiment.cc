#include "renders/render_experiment.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>

#include <filesystem>
#include <tuple>

#include "renders/ffmpeg_encoder.h"
#include "renders/frame_recorder.h"
#include "renders/gl_context.h"
#include "renders/palette.h"
#include "renders/plots.h"

namespace crane::renders {

RenderResult RenderExperiment(const RenderOptions& o) {
  const auto& s = o.settings;
  const std::string model_path = o.experiment.model_path.empty() ? sim::DefaultModelPath() : o.experiment.model_path;
  auto model = sim::LoadModel(model_path);
  if (s.width < 64 || s.height < 64 || s.width % 2 || s.height % 2) {
    throw InputError(fmt::format("--width {} --height {}: must be even and at least 64 (H.264 in yuv420p)",
                                      s.width, s.height));
  }
  if (s.width > model->vis.global.offwidth || s.height > model->vis.global.offheight) {
    throw InputError(fmt::format("--width {} --height {}: larger than the model's offscreen buffer {}x{} "
                                      "(<visual><global offwidth offheight> in {})",
                                      s.width, s.height, model->vis.global.offwidth, model->vis.global.offheight,
                                      model_path));
  }
  if (!(s.fps >= 1.0 && s.fps <= 240.0)) throw InputError(fmt::format("--fps {}: must be in [1, 240]", s.fps));
  if (!FfmpegEncoder::Available())
    throw RenderError("ffmpeg is not installed (apt-get install ffmpeg, or scripts/setup.sh)");
  if (o.plots && !GnuplotAvailable()) throw RenderError("gnuplot is not installed (apt-get install gnuplot-nox)");
  if (o.experiment.out_dir.empty()) throw InputError("rendering needs an output folder");
  const std::string video =
      o.video.empty() ? fmt::format("{}/{}.mp4", o.experiment.out_dir, o.experiment.name) : o.video;
  if (!o.video.empty()) CheckVideoExtension(o.video, "--video");
  // The video's folder, created as --out's is (studies::RunExperiment), before anything runs.
  if (const auto dir = std::filesystem::path(video).parent_path(); !dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      throw IoError(fmt::format("--video {}: {}: cannot create the folder: {}", video, dir.string(), ec.message()));
    }
  }

  // Record every run at the frame times while the experiment runs.
  const auto specs = studies::ExperimentRuns(o.experiment);
  std::vector<FrameRecorder> recorders(specs.size(), FrameRecorder(s.fps));
  std::vector<studies::StepObserver> observers;
  for (auto& r : recorders) observers.push_back([&r](const mjModel* m, const mjData* d) { r(m, d); });
  RenderResult out;
  out.report = studies::RunExperiment(o.experiment, observers);
  if (!out.report.completed) throw RenderError("a run failed; nothing rendered (see the summary)");

  // Solid: the compensated run (the last, or the one named so: a path's fourth
  // run is the paper's configuration); ghost: the one before; reference: the
  // unloaded run's tip if there is one, else where the solid's tip starts.
  const int n = static_cast<int>(specs.size());
  int solid = n - 1;
  for (int i = 0; i < n; ++i)
    if (specs[i].name == "compensated") solid = i;
  const int ghost = solid - 1;
  const int reference = specs[0].payload_kg == 0.0 ? 0 : -1;
  int frames = static_cast<int>(recorders[solid].frames().size());
  for (const auto& r : recorders) frames = std::min<int>(frames, r.frames().size());
  // Each run's name and colour are its part's (renders/palette.h).
  auto track = [&](int run) {
    TipTrack t;
    const Part part = PartOf(specs[run].payload_kg, specs[run].controller.static_compensation,
                             specs[run].controller.dynamic_compensation);
    t.name = RunLabel(part, specs[run].name);
    t.colour = PartColour(part);
    auto m = model.get();
    auto d = sim::MakeData(m);
    const sim::CraneModel crane(m);
    for (int k = 0; k < frames; ++k) {
      mju_copy(d->qpos, recorders[run].frames()[k].qpos.data(), m->nq);
      mj_kinematics(m, d.get());
      const auto tip = crane.Tip(d.get());
      t.x.push_back(tip.x);
      t.z.push_back(tip.z);
    }
    return t;
  };
  const TipTrack solid_t = track(solid), ghost_t = track(ghost);
  TipTrack ref_t = reference >= 0 ? track(reference) : solid_t;
  if (reference < 0) {  // where the solid tip starts, in grey: green is the unloaded run's
    ref_t.name = "start";
    ref_t.colour = kStartColour;
    std::fill(ref_t.x.begin(), ref_t.x.end(), solid_t.x.front());
    std::fill(ref_t.z.begin(), ref_t.z.end(), solid_t.z.front());
  }
  double x_max = 0, z_min = 1e9, z_max = -1e9;
  for (const TipTrack* t : {&solid_t, &ghost_t, static_cast<const TipTrack*>(&ref_t)})
    for (int k = 0; k < frames; ++k) {
      x_max = std::max(x_max, t->x[k]);
      z_min = std::min(z_min, t->z[k] - 2.0);  // the payload hangs below
      z_max = std::max(z_max, t->z[k]);
    }

  RenderSettings with_window = s;  // the motion's window, from the summary
  std::tie(with_window.motion_from, with_window.motion_to) = MotionWindowOf(out.report.summary);
  out.video = video;
  const auto start = std::chrono::steady_clock::now();
  {
    GlContext gl(s.width, s.height);
    ComparisonRenderer renderer(model.get(), with_window, x_max, z_min, z_max);
    FfmpegEncoder video(out.video, s.width, s.height, s.fps, s.best);
    std::vector<unsigned char> rgb;
    for (int k = 0; k < frames; ++k) {
      renderer.Render(k, k / s.fps, recorders[solid].frames()[k].qpos.data(), recorders[ghost].frames()[k].qpos.data(),
                      solid_t, ghost_t, ref_t, rgb);
      video.Write(rgb.data());
      if (o.progress) o.progress(k + 1, frames);
    }
    video.Finish();
  }
  out.render_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.frames = frames;
  if (o.plots) {
    out.plots = WritePlots(o.experiment.name, PlotRunsOf(out.report.summary), o.experiment.out_dir,
                           MotionWindowOf(out.report.summary));
  }
  return out;
}

}  // namespace crane::renders
