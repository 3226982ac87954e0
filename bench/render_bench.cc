// Google Benchmark: what rendering costs. Frames of the comparison scene at
// 640x480 with each quality setting on its own, the tips' close-up's share of
// a frame (the same frames with and without it, alternating, in one process),
// then rendering plus H.264 encoding of a clip at `fast` and `best`. llvmpipe's threads are read from
// LP_NUM_THREADS when the process starts: run this binary with
// LP_NUM_THREADS=1 and =2 to see what they cost.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "controller/kinematics/paper_paths.h"
#include "renders/comparison_renderer.h"
#include "renders/ffmpeg_encoder.h"
#include "renders/gl_context.h"
#include "sim/analysis.h"
#include "sim/model.h"

namespace {
using namespace crane;

struct Scene {
  sim::ModelPtr m = sim::LoadModel(sim::DefaultModelPath());
  sim::DataPtr d = sim::MakeData(m.get());
  // The palette's names and colours, as crane render gives them.
  renders::TipTrack solid{"compensated", renders::PartColour(renders::Part::kCompensated), {}, {}},
      ghost{"uncompensated", renders::PartColour(renders::Part::kUncompensated), {}, {}},
      reference{"unloaded", renders::PartColour(renders::Part::kUnloaded), {}, {}};
  // The lab path's end at rest; the tracks at its tip, the uncompensated 57 mm below, drifting 1 mm a
  // frame: the close-up looks at the crane's tip, as in a run.
  Scene() {
    const sim::CraneModel c(m.get());
    sim::SolveStatic(m.get(), d.get(), c, controller::kLabPathEnd);
    const auto tip = c.Tip(d.get());
    for (int k = 0; k < 300; ++k) {
      for (auto* t : {&solid, &ghost, &reference}) {
        t->x.push_back(tip.x + 0.001 * k);
        t->z.push_back(tip.z - (t == &ghost ? 0.057 : 0.0));
      }
    }
  }
};

// arg: 0 fast, 1 shadows, 2 reflections, 3 4x multisampling, 4 best (all three).
void BM_RenderFrame(benchmark::State& state) {
  Scene s;
  renders::RenderSettings rs{640, 480, 30.0, state.range(0) == 4};
  renders::GlContext gl(rs.width, rs.height);
  renders::ComparisonRenderer r(s.m.get(), rs, 9.0, -1.0, 3.5);
  r.SetFeatures(state.range(0) == 1 || state.range(0) == 4, state.range(0) == 2 || state.range(0) == 4);
  if (state.range(0) == 3) r.SetSamples(s.m.get(), 4);
  std::vector<unsigned char> rgb;
  int k = 0;
  for (auto _ : state) {
    r.Render(k, k / 30.0, s.d->qpos, s.d->qpos, s.solid, s.ghost, s.reference, rgb);
    k = (k + 1) % 300;
  }
  const char* names[] = {"fast", "shadows", "reflections", "4x multisampling", "best"};
  state.SetLabel(names[state.range(0)]);
  state.counters["fps"] = benchmark::Counter(state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame)->DenseRange(0, 4)->UseRealTime()->Unit(benchmark::kMillisecond);

// The close-up's cost: one renderer, fast, frames alternately with and without it (so that a
// machine's load falls on both alike), each timed on its own.
void BM_CloseUpCost(benchmark::State& state) {
  Scene s;
  renders::RenderSettings rs{640, 480, 30.0, false};
  renders::GlContext gl(rs.width, rs.height);
  renders::ComparisonRenderer r(s.m.get(), rs, 9.0, -1.0, 3.5);
  std::vector<unsigned char> rgb;
  double with_s = 0.0, without_s = 0.0;
  int k = 0;
  for (auto _ : state) {
    for (const bool on : {true, false}) {
      r.SetCloseUp(on);
      const auto t0 = std::chrono::steady_clock::now();
      r.Render(k, k / 30.0, s.d->qpos, s.d->qpos, s.solid, s.ghost, s.reference, rgb);
      benchmark::DoNotOptimize(rgb.data());
      (on ? with_s : without_s) += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    k = (k + 1) % 300;
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["fps_with"] = n / with_s;
  state.counters["fps_without"] = n / without_s;
  state.counters["close_up_pct"] = 100.0 * (with_s - without_s) / with_s;  // of the frame time with it
  state.SetLabel("fast; two frames an iteration");
}
BENCHMARK(BM_CloseUpCost)->MinTime(3.0)->UseRealTime()->Unit(benchmark::kMillisecond);

// Render and encode 300 frames (10 s at 30 fps): arg 0 fast, 1 best.
void BM_RenderAndEncodeClip(benchmark::State& state) {
  Scene s;
  renders::RenderSettings rs{640, 480, 30.0, state.range(0) == 1};
  renders::GlContext gl(rs.width, rs.height);
  renders::ComparisonRenderer r(s.m.get(), rs, 9.0, -1.0, 3.5);
  std::vector<unsigned char> rgb;
  for (auto _ : state) {
    renders::FfmpegEncoder video("/tmp/crane_render_bench.mp4", rs.width, rs.height, rs.fps, rs.best);
    for (int k = 0; k < 300; ++k) {
      r.Render(k, k / 30.0, s.d->qpos, s.d->qpos, s.solid, s.ghost, s.reference, rgb);
      video.Write(rgb.data());
    }
    video.Finish();
  }
  std::remove("/tmp/crane_render_bench.mp4");
  state.SetLabel(state.range(0) == 1 ? "best" : "fast");
  state.counters["fps"] = benchmark::Counter(300.0 * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["x_realtime"] = benchmark::Counter(10.0 * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderAndEncodeClip)->Arg(0)->Arg(1)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
