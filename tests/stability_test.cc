// The dynamic compensator's stability analysis (studies/stability.h) and
// `crane stability`'s handling of bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "controller/deflection_controller.h"
#include "controller/filter/tip_frequency.h"
#include "sim/model.h"
#include "sim/plant.h"
#include "sim/sim_crane.h"
#include "studies/stability.h"

namespace crane {
namespace {

using studies::LinearCompensator;
using studies::LinearPlant;

constexpr double kXt = 3.2;  // [m]
const kinematics::CylinderPositions kPose{0.395, 0.6151, kXt};

const LinearPlant& Plant() {
  static const LinearPlant p = studies::LinearizePlant(sim::DefaultModelPath(), kPose, 581.0);
  return p;
}
LinearCompensator Compensator() { return studies::LinearizeCompensator(controller::EstimatedTipFrequency(kXt), 0.01); }

// The linear compensator is the controller's dynamic path: u_comp of
// DeflectionController (position control off, eq. 66 off) for a load
// pressure that wanders, step for step, after the bandpass's priming step.
TEST(Stability, CompensatorIsTheControllersDynamicPath) {
  controller::ControllerConfig cfg;
  cfg.position_control = false;
  cfg.dynamic_compensation = true;
  cfg.deadband_compensation = false;
  cfg.k_pl = 0.05;
  controller::DeflectionController ctrl(cfg, nullptr);
  const LinearCompensator c = Compensator();
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3);  // [bar]
  const double p0 = 115.0;                            // [bar]
  Eigen::Vector3d z(0.0, 0.0, 0.0);
  double p = p0, worst = 0.0, largest = 0.0;
  for (int k = 0; k < 300; ++k) {
    controller::CraneState s;
    s.time = 0.01 * k;
    s.position = {0.395, 0.6151, kXt};
    p += noise(rng);
    s.p_a = {p * 1e5, 80e5, 50e5};
    s.p_b = {0.0, 10e5, 10e5};
    const double u = ctrl.Step(s).u_comp;
    const double dev = p - p0;  // the linear system's input: the deviation from rest
    if (k == 0) {
      EXPECT_EQ(u, 0.0);  // priming: x_prev takes the first reading
      z << dev, 0.0, 0.0;
      continue;
    }
    const double lin = cfg.k_pl * (c.c.dot(z) + c.d * dev);
    z = c.a * z + c.b * dev;
    worst = std::max(worst, std::abs(u - lin));
    largest = std::max(largest, std::abs(u));
  }
  EXPECT_GT(largest, 0.01);
  EXPECT_LT(worst, 1e-12 * std::max(1.0, largest) + 1e-12);
}

// Nonlinear lockstep (the valve the linearization has: no overlap, eq. 66
// off) from the settled pose with the flexible joint given a small velocity,
// minus the same without it, against the linear closed loop from that
// perturbation: the load pressure over 1.5 s at the shipped k_pL and at 0.
// A sign error, a cycle of delay or a wrong period map would be far off.
// With the valve in the loop the linear model has the mean of the two
// directions' flows (centred differences about a closed spool: out-stroke
// feeds the a-side, in-stroke finds it shut by the counterbalance valve), and
// the first half-cycle, all out-stroke, is damped more than it predicts:
// measured 18% of the peak at the shipped k_pL, against 1000% with the sign
// of u_comp reversed. Hence 25% with the valve; 2% without (measured 0.3%).
void CompareClosedLoop(double k_pl, double tolerance) {
  const LinearPlant& lp = Plant();
  const LinearCompensator lc = Compensator();
  const double dv = 2e-3;  // flexible joint velocity [rad/s]
  const int periods = 150;
  auto nonlinear = [&](double perturbation) {
    auto model = sim::LoadModel(sim::DefaultModelPath(), {{"main", {{"deadband_scale", 0.0}}}});
    mjModel* m = model.get();
    auto data = sim::MakeData(m);
    mjData* d = data.get();
    const sim::CraneModel crane(m);
    scenario::RunSpec spec;
    spec.from = spec.to = kPose;
    sim::PreparePlant(m, d, crane, spec);
    for (int i = 0; i < 2000; ++i) mj_step(m, d);  // as LinearizePlant settles
    d->qvel[crane.flex_dof()] += perturbation;
    sim::SimulatedCrane io(m, d, crane);
    controller::ControllerConfig cfg;
    cfg.position_control = false;
    cfg.dynamic_compensation = true;
    cfg.deadband_compensation = false;
    cfg.k_pl = k_pl;
    controller::DeflectionController ctrl(cfg, nullptr);
    std::vector<double> pl;
    controller::CraneState s;
    io.Configure(d->time);
    io.Activate(d->time);
    const double t0 = d->time;
    for (int k = 0; k < periods; ++k) {
      const double t = t0 + 0.01 * k;
      EXPECT_EQ(io.Read(t, 0.01, s), controller::IoStatus::kOk);
      const auto& o = ctrl.Step(s);
      pl.push_back(o.p_load_bar);
      EXPECT_EQ(io.Write(t, 0.01, o.command), controller::IoStatus::kOk);
    }
    return pl;
  };
  const auto with = nonlinear(dv), without = nonlinear(0.0);
  // The linear loop: the first step primes the bandpass (u = 0, x_prev = y_0).
  const int ns = static_cast<int>(lp.phi.rows());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(ns);
  x(lp.nv + sim::CraneModel(sim::LoadModel(sim::DefaultModelPath()).get()).flex_dof()) = dv;
  Eigen::Vector3d z = Eigen::Vector3d::Zero();
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < periods; ++k) {
    const double y = lp.c_pl.dot(x);
    double u = 0.0;
    if (k == 0) {
      z << y, 0.0, 0.0;
    } else {
      u = k_pl * (lc.c.dot(z) + lc.d * y);
      z = lc.a * z + lc.b * y;
    }
    x = lp.phi * x + lp.gamma * u;
    const double measured = with[k] - without[k];
    worst = std::max(worst, std::abs(measured - y));
    peak = std::max(peak, std::abs(measured));
  }
  EXPECT_GT(peak, 0.05) << "the perturbation should ring the load pressure by a measurable amount [bar]";
  EXPECT_LT(worst, tolerance * peak) << "k_pL " << k_pl << ": linear and nonlinear load pressure differ by " << worst
                               << " bar of a peak of " << peak << " bar";
}

TEST(Stability, LinearizationReproducesTheOpenLoop) { CompareClosedLoop(0.0, 0.02); }
TEST(Stability, LinearizationReproducesTheClosedLoop) { CompareClosedLoop(controller::ControllerConfig{}.k_pl, 0.25); }

TEST(Stability, MarginIsFiniteAboveTheShippedGainAndTheRadiusCrossesOneThere) {
  const LinearPlant& p = Plant();
  const LinearCompensator c = Compensator();
  const studies::Margin m = studies::FindMargin(p, c);
  const double shipped = controller::ControllerConfig{}.k_pl;
  ASSERT_TRUE(std::isfinite(m.k_pl));
  EXPECT_GT(m.k_pl, shipped);
  EXPECT_LT(m.k_pl, 100.0);
  EXPECT_LT(m.rho_open, 1.0);
  EXPECT_LT(studies::ClosedLoopRadius(p, c, shipped).rho, 1.0);
  EXPECT_LT(studies::ClosedLoopRadius(p, c, 0.99 * m.k_pl).rho, 1.0);
  EXPECT_GT(studies::ClosedLoopRadius(p, c, 1.01 * m.k_pl).rho, 1.0);
  // The drift modes (oil locked in the chambers) are the same at the margin: no loop mode slowed into them.
  EXPECT_EQ(m.drift_modes, m.drift_modes_at_margin);
  EXPECT_GT(m.drift_modes, 0);
  // The compensator damps the first vertical mode at the shipped gain.
  const auto open = studies::ClosedLoopVerticalMode(p, c, 0.0), on = studies::ClosedLoopVerticalMode(p, c, shipped);
  EXPECT_GT(open.omega, 0.8 * controller::EstimatedTipFrequency(kXt));
  EXPECT_LT(open.omega, 1.2 * controller::EstimatedTipFrequency(kXt));
  EXPECT_LT(open.damping_ratio, 0.1);
  EXPECT_GT(on.damping_ratio, 3.0 * open.damping_ratio);
}

// The envelope fit on signals of known growth and decay.
TEST(Stability, EnvelopeFitTellsGrowthFromDecay) {
  auto signal = [](double sigma, double drift) {
    std::vector<double> t, p;
    for (int i = 0; i <= 20000; ++i) {
      t.push_back(i * 1e-3);
      p.push_back(120.0 + drift * t.back() + 0.5 * std::exp(sigma * (t.back() - 2.0)) * std::sin(60.0 * t.back()));
    }
    return std::make_pair(t, p);
  };
  const auto [tg, pg] = signal(0.1, 0.3);
  const auto g = studies::FitEnvelope(tg, pg, 2.0, false);
  EXPECT_EQ(g.verdict, "grows");
  EXPECT_NEAR(g.growth_rate, 0.1, 0.01);
  EXPECT_NEAR(g.omega, 60.0, 1.0);
  const auto [td, pd] = signal(-0.5, -0.3);
  const auto dcy = studies::FitEnvelope(td, pd, 2.0, false);
  EXPECT_EQ(dcy.verdict, "decays");
  EXPECT_NEAR(dcy.growth_rate, -0.5, 0.05);
  const auto [tc, pc] = signal(0.0, 0.0);
  EXPECT_EQ(studies::FitEnvelope(tc, pc, 2.0, false).verdict, "persists");
}

TEST(Stability, GridIncludesTheRangesEnd) {
  studies::StabilityOptions o;
  const auto xs = studies::StabilityGrid(o);
  ASSERT_EQ(xs.size(), 8u);
  EXPECT_DOUBLE_EQ(xs.front(), 2.0);
  EXPECT_NEAR(xs[6], 4.4, 1e-12);
  EXPECT_DOUBLE_EQ(xs.back(), 4.6);
}

struct Result {
  int code;
  std::string out;
};
Result RunCrane(const std::string& args) {
  const std::string cmd = std::string(CRANE_BIN) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(Stability, BadOptionsExitTwoNamingTheOptionAndValue) {
  for (const auto& [args, names] : std::vector<std::pair<std::string, std::string>>{
           {"--xt-step 0", "--xt-step 0"},
           {"--xt-from 0.5", "--xt-from 0.5"},
           {"--xt-from 4 --xt-to 3", "--xt-to 3"},
           {"--above 0.9", "--above 0.9"},
           {"--xt-from abc", "--xt-from"},
       }) {
    const Result r = RunCrane("stability --time-domain off --no-plots --out '' " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(names), std::string::npos) << args << ": " << r.out;
  }
}

}  // namespace
}  // namespace crane
