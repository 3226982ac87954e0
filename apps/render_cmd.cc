// crane render EXPERIMENT: the experiment's runs, the comparison video
// (OSMesa, ffmpeg) and the plots (gnuplot), into the output folder.
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>

#include "apps/cli.h"
#include "controller/estimator/estimator.h"
#include "renders/gl_context.h"
#include "renders/render_experiment.h"

namespace crane::apps {

namespace {
struct RenderArgs {
  ExperimentArgs experiment;
  std::string video, quality = "fast", layout = "ghost";
  int width = 640, height = 480;
  double fps = 30.0;
  bool json = false, no_plots = false, no_close_up = false;
};
}  // namespace

int RenderAndReport(renders::RenderOptions r, bool json, const std::string& layout) {
  const bool tty = isatty(fileno(stderr));
  const auto start = std::chrono::steady_clock::now();
  r.progress = [&](int done, int total) {
    if (!tty || (done % 10 && done != total)) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fmt::print(stderr, "\rrender: {}/{} frames, {:.0f} s left   ", done, total, s / done * (total - done));
    if (done == total) fmt::print(stderr, "\n");
  };
  renders::RenderResult out;
  try {
    out = renders::RenderExperiment(r);
  } catch (const renders::RenderError& err) {
    fmt::print(stderr, "crane: render: {}\n", err.what());
    return 1;
  }
  auto summary = out.report.summary;
  summary["video"] = out.video;
  summary["frames"] = out.frames;
  summary["render_wall_s"] = out.render_wall_s;
  summary["render_fps"] = out.frames / out.render_wall_s;
  // Video seconds per wall second of rendering and encoding.
  summary["render_realtime_factor"] = out.frames / r.settings.fps / out.render_wall_s;
  summary["layout"] = layout;
  summary["close_up"] = r.settings.close_up;
  summary["plots"] = out.plots;
  if (json) {
    fmt::print("{}\n", summary.dump(2));
  } else {
    PrintExperimentTable(out.report.summary);
    fmt::print("  rendered {} frames ({}x{}, {} fps, {}, {}{}) in {:.1f} s: {:.1f} frames/s, {:.2f}x real time\n",
               out.frames, r.settings.width, r.settings.height, r.settings.fps, r.settings.best ? "best" : "fast",
               layout, r.settings.close_up ? "" : ", no close-up", out.render_wall_s, out.frames / out.render_wall_s,
               out.frames / r.settings.fps / out.render_wall_s);
    fmt::print("  wrote {}\n", out.video);
    for (const auto& p : out.plots) fmt::print("  wrote {}\n", p);
  }
  return out.report.ok ? 0 : 1;
}

Action AddRender(CLI::App& sub) {
  auto o = std::make_shared<RenderArgs>();
  AddExperimentArgs(sub, o->experiment);
  sub.add_option("--video", o->video,
                 "Video file, .mp4, .mkv or .mov (H.264); its folder is created (default: <out>/<experiment>.mp4)");
  sub.add_option("--width", o->width, "Frame width [px], even")->capture_default_str();
  sub.add_option("--height", o->height, "Frame height [px], even")->capture_default_str();
  sub.add_option("--fps", o->fps, "Frames per second of simulated time [1/s] (range [1, 240])")->capture_default_str();
  sub.add_option("--quality", o->quality, "fast, or best (shadows, reflections, 4x multisampling)")
      ->capture_default_str()
      ->check(CLI::IsMember({"fast", "best"}));
  sub.add_option("--layout", o->layout,
                 "ghost: the uncompensated run as a translucent ghost over the compensated; side-by-side: the two "
                 "runs in two halves (either way with the close-up of the tips, bottom left, unless --no-close-up)")
      ->capture_default_str();
  sub.add_flag("--no-plots", o->no_plots, "Skip the PNG plots");
  sub.add_flag("--no-close-up", o->no_close_up, "Without the tips' close-up (bottom left)");
  sub.add_flag("--json", o->json, "Print the summary as JSON");
  return [o]() -> int {
    renders::RenderOptions r;
    r.experiment = ExperimentOptionsFrom(o->experiment);
    r.video = o->video;
    r.settings.width = o->width;
    r.settings.height = o->height;
    r.settings.fps = o->fps;
    r.settings.best = o->quality == "best";
    r.settings.layout = renders::ParseLayout(o->layout);  // InputError naming --layout: exit code 2
    r.settings.close_up = !o->no_close_up;
    r.plots = !o->no_plots;
    return RenderAndReport(r, o->json, o->layout);
  };
}

}  // namespace crane::apps
