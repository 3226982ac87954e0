// Google Benchmark: one mj_step of the crane (hydraulic plugins against
// built-in servos), and the kinematics the compensator calls every 10 ms.
#include <benchmark/benchmark.h>

#include "controller/deflection_controller.h"
#include "controller/estimator/campaign_file.h"
#include "controller/estimator/training.h"
#include "controller/kinematics/nominal.h"
#include "controller/kinematics/paper_paths.h"
#include "hydraulics/circuit.h"
#include "plugins/hydraulic_plugins.h"
#include "sim/analysis.h"
#include "sim/model.h"
#include "studies/batch.h"
#include "studies/experiments.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <limits>

namespace {
using namespace crane;

// One mj_step of the crane at rest at the laboratory start, held by the
// hydraulic plugins (arg 1, mjcf/crane.xml) or by built-in servos (arg 0,
// mjcf/crane_servo.xml): the plugins' cost is the difference.
void BM_MjStepCrane(benchmark::State& state) {
  const bool hydraulic = state.range(0) == 1;
  auto m = sim::LoadModel(hydraulic ? sim::DefaultModelPath() : sim::ServoModelPath());
  auto d = sim::MakeData(m.get());
  const sim::CraneModel crane(m.get());
  sim::SolveStatic(m.get(), d.get(), crane, controller::kLabPathStart);
  sim::HoldWithActuators(m.get(), d.get(), crane);
  for (auto _ : state) {
    mj_step(m.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  state.SetLabel(hydraulic ? "hydraulic plugins" : "built-in servos");
  state.counters["realtime_x"] = benchmark::Counter(
      state.iterations() * m->opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MjStepCrane)->Arg(1)->Arg(0);

// The two figures in one run: mj_step of the hydraulic crane and of
// the servo structure [us] (both at rest at the laboratory start, as
// BM_MjStepCrane), their ratio, the hydraulic crane's real-time factor at its
// 1 ms step, and the share of the hydraulic step spent in the hydraulics
// library (the three circuits' Step* and forces on the same states, timed
// alone; the plugins' MuJoCo callbacks, LinkageTable::Eval and MuJoCo's act
// integration are the rest of the difference). Blocks of 200 steps
// alternate between the two models and the fastest block of each counts:
// on a loaded machine that is the least disturbed one, and both models see
// the same conditions.
void BM_MjStepBreakdown(benchmark::State& state) {
  auto mh = sim::LoadModel(sim::DefaultModelPath());
  auto ms = sim::LoadModel(sim::ServoModelPath());
  auto dh = sim::MakeData(mh.get());
  auto ds = sim::MakeData(ms.get());
  const sim::CraneModel ch(mh.get()), cs(ms.get());
  sim::SolveStatic(mh.get(), dh.get(), ch, controller::kLabPathStart);
  sim::HoldWithActuators(mh.get(), dh.get(), ch);
  sim::SolveStatic(ms.get(), ds.get(), cs, controller::kLabPathStart);
  sim::HoldWithActuators(ms.get(), ds.get(), cs);
  const auto& acts = ch.actuators();
  const auto* main = plugins::CylinderCircuitOf(mh.get(), dh.get(), acts[0]);
  const auto* knuckle = plugins::CylinderCircuitOf(mh.get(), dh.get(), acts[1]);
  const auto* tele = plugins::TelescopeCircuitOf(mh.get(), dh.get(), acts[2]);
  if (main == nullptr || knuckle == nullptr || tele == nullptr) {
    state.SkipWithError("the hydraulic model's plugins were not found");
    return;
  }
  auto read = [&](int a) {
    const mjtNum* x = dh->act + mh->actuator_actadr[acts[a]];
    return hydraulics::CircuitState{x[0], x[1], x[2], x[3]};
  };
  const hydraulics::CircuitState xm = read(0), xk = read(1), xt = read(2);
  std::array<double, 4> s{}, v{};
  for (int i = 0; i < 4; ++i) s[i] = dh->qpos[mh->jnt_qposadr[mh->actuator_trnid[2 * acts[2 + i]]]];
  const double dt = mh->opt.timestep;
  constexpr int kBlock = 200;
  using clock = std::chrono::steady_clock;
  auto steps = [&](const mjModel* m, mjData* d) {
    const auto t0 = clock::now();
    for (int i = 0; i < kBlock; ++i) mj_step(m, d);
    return std::chrono::duration<double, std::micro>(clock::now() - t0).count() / kBlock;
  };
  double sink = 0.0;
  auto library = [&] {
    const auto t0 = clock::now();
    for (int i = 0; i < kBlock; ++i) {
      hydraulics::CircuitState a = xm, b = xk, c = xt;
      hydraulics::StepCylinder(*main, a, 0.0, 0.3, 0.0, dt);
      hydraulics::StepCylinder(*knuckle, b, 0.0, 0.3, 0.0, dt);
      hydraulics::StepTelescope(*tele, c, 0.0, s, v, dt);
      sink += hydraulics::CylinderForce(*main, a, 0.0) + hydraulics::CylinderForce(*knuckle, b, 0.0);
      for (int k = 0; k < 4; ++k) sink += hydraulics::TelescopeForce(*tele, c, k, 0.0);
      benchmark::DoNotOptimize(sink);
    }
    return std::chrono::duration<double, std::micro>(clock::now() - t0).count() / kBlock;
  };
  // The constraint solver's work differs with the state the two models hold: rows and iterations per step.
  auto solver = [](const mjData* d, double& rows, double& iterations) {
    rows += d->nefc;
    for (int i = 0; i < std::max(1, std::min(d->nisland, mjNISLAND)); ++i) iterations += d->solver_niter[i];
  };
  double hyd = std::numeric_limits<double>::infinity(), servo = hyd, lib = hyd;
  double rows_h = 0, rows_s = 0, iter_h = 0, iter_s = 0;
  for (auto _ : state) {
    hyd = std::min(hyd, steps(mh.get(), dh.get()));
    servo = std::min(servo, steps(ms.get(), ds.get()));
    lib = std::min(lib, library());
    solver(dh.get(), rows_h, iter_h);
    solver(ds.get(), rows_s, iter_s);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["hydraulic_nefc"] = rows_h / n;
  state.counters["servo_nefc"] = rows_s / n;
  state.counters["hydraulic_solver_iter"] = iter_h / n;
  state.counters["servo_solver_iter"] = iter_s / n;
  state.counters["hydraulic_us"] = hyd;
  state.counters["servo_us"] = servo;
  state.counters["ratio"] = hyd / servo;
  state.counters["realtime_x"] = dt / (hyd * 1e-6);
  state.counters["library_us"] = lib;
  state.counters["library_share"] = lib / hyd;
}
BENCHMARK(BM_MjStepBreakdown)->Iterations(500)->Unit(benchmark::kMillisecond);

// The hydraulic crane moving: every valve at 60 % out-stroke, restarted from
// the laboratory start every 5 s of simulated time (restarts excluded).
void BM_MjStepCraneMoving(benchmark::State& state) {
  auto m = sim::LoadModel(sim::DefaultModelPath());
  auto d = sim::MakeData(m.get());
  auto start = sim::MakeData(m.get());
  const sim::CraneModel crane(m.get());
  sim::SolveStatic(m.get(), start.get(), crane, controller::kLabPathStart);
  sim::HoldWithActuators(m.get(), start.get(), crane);
  for (int a : crane.actuators()) start->ctrl[a] = 0.6;
  mj_copyData(d.get(), m.get(), start.get());
  for (auto _ : state) {
    if (d->time > 5.0) {
      state.PauseTiming();
      mj_copyData(d.get(), m.get(), start.get());
      state.ResumeTiming();
    }
    mj_step(m.get(), d.get());
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  state.counters["realtime_x"] = benchmark::Counter(
      state.iterations() * m->opt.timestep, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MjStepCraneMoving);

void BM_ForwardKinematics(benchmark::State& state) {
  const auto& g = controller::NominalGeometry();
  double tm = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::ForwardKinematics(g.dh, tm, -0.4, 3.0));
    tm += 1e-9;
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_InverseKinematics(benchmark::State& state) {
  const auto& g = controller::NominalGeometry();
  const auto tip = kinematics::ForwardKinematics(g.dh, 0.3, -0.4, 3.0);
  double x = tip.x;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::InverseKinematics(g.dh, {x, tip.z}, 3.0));
    x += 1e-9;
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_ActuatorKinematics(benchmark::State& state) {
  const auto& g = controller::NominalGeometry();
  double xm = 0.4;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::CylindersToJoints(g, {xm, 0.6, 3.0}));
    xm += 1e-9;
  }
}
BENCHMARK(BM_ActuatorKinematics);

// Arg 0: Table 4's polynomials (eq. 29); arg 1: the exact inverse of eq. 28.
void BM_InverseActuatorKinematics(benchmark::State& state) {
  const auto& g = controller::NominalGeometry();
  const auto method = state.range(0) == 0 ? kinematics::InverseMethod::kPolynomial : kinematics::InverseMethod::kExact;
  state.SetLabel(state.range(0) == 0 ? "polynomial" : "exact");
  double t = 0.3;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kinematics::JointsToCylinders(g, {t, -0.4, 3.0}, method));
    t += 1e-9;
  }
}
BENCHMARK(BM_InverseActuatorKinematics)->Arg(0)->Arg(1);


// One 100 Hz controller step with every block on (path control, static
// compensator with payload adaptation, dynamic compensator), the project's
// estimator. Goal: at most 5 us.
void BM_ControllerStep(benchmark::State& state) {
  const auto est = controller::DeflectionEstimator::Load(scenario::DefaultWeightsPath());
  controller::ControllerConfig c;
  c.static_compensation = c.dynamic_compensation = c.payload_adaptation = true;
  controller::DeflectionController ctrl(c, controller::NominalGeometry(), &est);
  ctrl.SetPath(controller::Trajectory({0.395, 0.6151, 4.168}, {0.4869, 0.6161, 2.015}, 0.5, 20.0));
  controller::CraneState s;
  s.position = {0.42, 0.615, 3.5};
  s.p_a = {130e5, 116e5, 20e5};
  s.p_b = {10e5, 10e5, 22e5};
  double t = 0;
  for (auto _ : state) {
    s.time = t;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * t);
    benchmark::DoNotOptimize(ctrl.Step(s).command.u[0]);
    t = t < 25.0 ? t + 0.01 : 0.0;
  }
}
BENCHMARK(BM_ControllerStep);

// Training on the project's campaign (data/campaign_581kg.csv, every 7th
// pose held out): Levenberg-Marquardt (arg 0, the default) against the
// paper's backpropagation, 3e5 iterations (arg 1).
void BM_TrainEstimator(benchmark::State& state) {
  const std::string path =
      std::string(scenario::DefaultWeightsPath())
          .replace(scenario::DefaultWeightsPath().rfind('/'), std::string::npos, "/campaign_581kg.csv");
  const auto all = controller::DeflectionSamples(controller::ReadCampaign(path), controller::kNominalPayloadKg, path);
  std::vector<controller::Sample> train, held;
  controller::SplitHeldOut(all, 7, train, held);
  controller::TrainingOptions o;
  o.method =
      state.range(0) == 0 ? controller::TrainingMethod::kLevenbergMarquardt : controller::TrainingMethod::kBackprop;
  double rms = 0;
  for (auto _ : state) rms = controller::Train(train, held, o).info().held_out_rms_mm;
  state.SetLabel(state.range(0) == 0 ? "levenberg-marquardt" : "backprop (paper)");
  state.counters["held_out_rms_mm"] = rms;
}
BENCHMARK(BM_TrainEstimator)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

// The whole lab-path experiment (three runs, in parallel on this machine's cores).
void BM_LabPathExperiment(benchmark::State& state) {
  studies::ExperimentOptions o;
  o.name = "lab-path";
  double factor = 0, simulated = 0;
  for (auto _ : state) {
    const auto r = studies::RunExperiment(o);
    factor = r.summary["realtime_factor"].get<double>();
    simulated = r.summary["simulated_s"].get<double>();
  }
  state.counters["simulated_s"] = simulated;
  state.counters["realtime_x"] = factor;
}
BENCHMARK(BM_LabPathExperiment)->Iterations(3)->Unit(benchmark::kSecond);


// A 16-case sweep (sweeps/payload-and-gain.yaml: 16 x 40 s of the section 6
// path) with 1 and 2 jobs: simulated seconds per wall second.
void BM_BatchThroughput(benchmark::State& state) {
  const auto sweep = studies::LoadSweep(std::string(CRANE_SOURCE_DIR) + "/sweeps/payload-and-gain.yaml");
  double simulated = 0, wall = 0;
  for (auto _ : state) {
    const auto dir = std::filesystem::temp_directory_path() / ("crane_bench_batch_" + std::to_string(state.range(0)));
    std::filesystem::remove_all(dir);
    studies::BatchOptions o;
    o.out_dir = dir.string();
    o.jobs = static_cast<int>(state.range(0));
    const auto start = std::chrono::steady_clock::now();
    const auto r = studies::RunBatch(sweep, o);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (const auto& row : r.rows) simulated += row["simulated_s"].get<double>();
    std::filesystem::remove_all(dir);
  }
  state.counters["cases"] = static_cast<double>(sweep.cases.size());
  state.counters["sim_s_per_wall_s"] = simulated / wall;
}
BENCHMARK(BM_BatchThroughput)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
