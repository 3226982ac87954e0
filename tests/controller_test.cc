// The controller's blocks against hand-computed cases (no MuJoCo).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <complex>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <nlohmann/json.hpp>
#include <random>

#include "controller/compensator/static_compensator.h"
#include "controller/deflection_controller.h"
#include "controller/estimator/campaign_file.h"
#include "controller/estimator/estimator.h"
#include "controller/estimator/training.h"
#include "controller/filter/bandpass.h"
#include "controller/filter/frequency_identifier.h"
#include "controller/filter/tip_frequency.h"
#include "controller/kinematics/paper_paths.h"
#include "controller/path/deadband.h"
#include "controller/path/trajectory.h"

#include "tests/alloc_counter.h"

namespace crane::controller {
namespace {

TEST(Deadband, Eq66AtAndAroundTheEdges) {
  const Deadband d{0.24, -0.22, 0.01};  // Table 6, main
  EXPECT_EQ(CompensateDeadband(d, 0.0), 0.0);
  // Inside the transition region: the straight line to the deadband edge.
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.005), 0.12);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.01), 0.24);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.005), -0.11);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.01), -0.22);
  // Past it: the deadband plus the rest of the range.
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 0.5), 0.24 + 0.76 * 0.5);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -0.5), -0.22 - 0.78 * 0.5);
  EXPECT_DOUBLE_EQ(CompensateDeadband(d, -1.0), -1.0);
  // The two branches meet where u+ + (1 - u+) u = u+ u / u~: continuous there.
  const double cross = 0.24 / (0.24 / 0.01 - 0.76);
  EXPECT_NEAR(CompensateDeadband(d, cross - 1e-12), CompensateDeadband(d, cross + 1e-12), 1e-9);
  // Continuous and monotonic everywhere.
  double prev = CompensateDeadband(d, -1.0);
  for (double u = -1.0 + 1e-4; u <= 1.0; u += 1e-4) {
    const double v = CompensateDeadband(d, u);
    EXPECT_GE(v, prev - 1e-15) << u;
    EXPECT_LT(v - prev, 24.0 * 1e-4 + 1e-12) << u;  // slope at most u+ / u~
    prev = v;
  }
}

// Eq. 58-62 as a z-domain transfer function: 2 (1-a) a (1 - z^-1) / (1 - a z^-1)^2.
TEST(Bandpass, MatchesItsZTransferFunction) {
  const double ts = 0.01, w = 7.6, a = 1.0 / (1.0 + w * ts);
  AdaptiveBandpass f(ts);
  double x1 = 0, y1 = 0, y2 = 0;
  std::srand(3);
  for (int k = 0; k < 3000; ++k) {
    const double x = 100.0 + 10.0 * std::sin(0.05 * k) + (std::rand() % 1000) * 1e-3;
    if (k == 0) x1 = x;  // primed: no step from zero
    const double y = 2.0 * a * y1 - a * a * y2 + 2.0 * (1.0 - a) * a * (x - x1);
    EXPECT_NEAR(f.Step(x, w), y, 1e-9) << k;
    y2 = y1, y1 = y, x1 = x;
  }
}

// Measured gain and phase of the digital filter against eq. 55.
std::complex<double> MeasuredResponse(double w_f, double w) {
  AdaptiveBandpass f(0.01);
  double ss = 0, sc = 0;
  const int settle = 20000, n = 40000;
  for (int k = 0; k < settle + n; ++k) {
    const double t = k * 0.01, y = f.Step(std::sin(w * t), w_f);
    if (k >= settle) ss += y * std::sin(w * t), sc += y * std::cos(w * t);
  }
  return {2.0 * ss / n, 2.0 * sc / n};  // y = Re * sin + Im * cos: gain |.|, phase arg
}

TEST(Bandpass, FollowsTheAnalyticBandpassOfEq55) {
  const double w_f = 7.6;
  const auto c = MeasuredResponse(w_f, w_f);
  EXPECT_NEAR(std::abs(c), 1.0, 0.05);
  EXPECT_NEAR(std::arg(c) * 180.0 / M_PI, 0.0, 2.0);
  for (double r : {0.5, 2.0}) {
    const auto m = MeasuredResponse(w_f, r * w_f);
    EXPECT_NEAR(std::abs(m), 2 * r / (1 + r * r), 0.1 * 0.8) << r;
  }
  // paper-checks.md: 0.963 at the centre, 0.788 at half, 0.755 at twice.
  EXPECT_NEAR(std::abs(c), 0.963, 0.002);
  EXPECT_NEAR(std::abs(MeasuredResponse(w_f, 0.5 * w_f)), 0.788, 0.002);
  EXPECT_NEAR(std::abs(MeasuredResponse(w_f, 2.0 * w_f)), 0.755, 0.002);
}

TEST(Bandpass, CentreFollowsTheTelescopeWithoutAStep) {
  // A constant load pressure gives no output while x_t, and so omega_f, moves.
  AdaptiveBandpass f(0.01);
  for (int k = 0; k < 2000; ++k) {
    const double xt = 4.168 - 2.153 * std::min(1.0, k / 1500.0);
    EXPECT_EQ(f.Step(123.4, EstimatedTipFrequency(xt)), 0.0) << k;
  }
  // With an oscillating input, a jump in omega_f does not jump the output.
  AdaptiveBandpass g(0.01);
  double prev = 0, biggest = 0, at_jump = 0;
  for (int k = 0; k < 2000; ++k) {
    const double w = k < 1000 ? EstimatedTipFrequency(4.168) : EstimatedTipFrequency(2.015);
    const double y = g.Step(120.0 + 5.0 * std::sin(6.5 * k * 0.01), w);
    if (k > 500 && k < 1000) biggest = std::max(biggest, std::abs(y - prev));
    if (k == 1000) at_jump = std::abs(y - prev);
    prev = y;
  }
  EXPECT_LT(at_jump, 1.2 * biggest);
}

// Frequency identification (not in the paper): synthetic load pressures at 100 Hz, eq. 54's
// value at Figure 15's pose as the prior.
constexpr double kPrior = EstimatedTipFrequency(3.288);  // 7.18 rad/s

TEST(FrequencyIdentifier, FindsADampedRingingsFrequencyThroughNoiseAndOffset) {
  // The static load pressure (120 bar), a load impulse's ringing at 1 s
  // (20 bar, damping ratio 0.05), white transducer noise of 0.5 bar.
  for (double omega : {6.3, 8.0}) {
    ASSERT_GT(std::abs(omega - kPrior), 0.1 * omega) << "eq. 54 must be far off for the test to mean anything";
    const double zeta = 0.05, omega_d = omega * std::sqrt(1 - zeta * zeta);
    FrequencyIdentifier id(0.01);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.5);
    double w = 0;
    for (int k = 0; k < 1500; ++k) {
      const double t = k * 0.01, r = t - 1.0;
      const double ring = r > 0 ? 20.0 * std::exp(-zeta * omega * r) * std::sin(omega_d * r) : 0.0;
      w = id.Step(120.0 + ring + noise(rng), kPrior);
      if (t < 1.0) {
        ASSERT_EQ(w, kPrior) << t;  // before the impulse: eq. 54 exactly
      }
    }
    EXPECT_GE(id.updates(), 4) << omega;
    EXPECT_NEAR(w, omega_d, 0.015 * omega_d) << omega;
    EXPECT_NEAR(id.last_measured(), omega_d, 0.015 * omega_d) << omega;
  }
}

TEST(FrequencyIdentifier, TracksAChangingFrequency) {
  // A sustained oscillation of 4 bar whose frequency steps from 6.5 to 7.8 rad/s at 30 s,
  // with noise and a slowly drifting static pressure (the crane moving).
  FrequencyIdentifier id(0.01);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.5);
  double phase = 0, w = 0, at_30 = 0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.01, omega = t < 30.0 ? 6.5 : 7.8;
    phase += omega * 0.01;
    w = id.Step(100.0 + 0.5 * t + 4.0 * std::sin(phase) + noise(rng), kPrior);
    if (k == 2999) at_30 = w;
  }
  EXPECT_NEAR(at_30, 6.5, 0.01 * 6.5);
  EXPECT_NEAR(w, 7.8, 0.01 * 7.8);
}

TEST(FrequencyIdentifier, HoldsEquation54WithoutExcitation) {
  // Noise and a drifting static pressure, x_t moving (the prior with it): eq. 54, exactly.
  FrequencyIdentifier id(0.01);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.5);
  for (int k = 0; k < 6000; ++k) {
    const double t = k * 0.01, prior = EstimatedTipFrequency(4.168 - 2.153 * std::min(1.0, t / 40.0));
    ASSERT_EQ(id.Step(130.0 - 20.0 * std::min(1.0, t / 40.0) + noise(rng), prior), prior) << t;
  }
  EXPECT_EQ(id.updates(), 0);
  EXPECT_EQ(id.ratio(), 1.0);

  // A strong oscillation outside the plausible range (a rope swing at 3 rad/s, 15 bar): held too.
  FrequencyIdentifier swing(0.01);
  for (int k = 0; k < 6000; ++k) {
    ASSERT_EQ(swing.Step(120.0 + 15.0 * std::sin(3.0 * k * 0.01) + noise(rng), kPrior), kPrior) << k;
  }
  EXPECT_EQ(swing.updates(), 0);

  // Isolated pulses (valve steps, a hard stop) ring the resonator at its own frequency, decaying
  // faster than a mode; they must not pull the estimate.
  FrequencyIdentifier pulses(0.01);
  for (int k = 0; k < 6000; ++k) {
    const bool pulse = k % 1000 >= 500 && k % 1000 < 510;
    ASSERT_EQ(pulses.Step(120.0 + (pulse ? 80.0 : 0.0) + noise(rng), kPrior), kPrior) << k;
  }
  EXPECT_EQ(pulses.updates(), 0);
}

TEST(FrequencyIdentifier, StaysWithinItsBounds) {
  // Oscillations just inside the plausible range [0.7, 1.4] x eq. 54 are followed there; one
  // outside it (1.6 x) is not this mode: the estimate holds at eq. 54.
  for (double ratio : {1.35, 0.75, 1.6}) {
    FrequencyIdentifier id(0.01);
    double w = 0;
    for (int k = 0; k < 6000; ++k) {
      w = id.Step(120.0 + 10.0 * std::sin(ratio * kPrior * k * 0.01), kPrior);
      ASSERT_GE(w, 0.7 * kPrior);
      ASSERT_LE(w, 1.4 * kPrior);
    }
    EXPECT_NEAR(w / kPrior, ratio > 1.4 ? 1.0 : ratio, 0.01) << ratio;
  }
}

TEST(FrequencyIdentifier, ControllerUsesEquation54UntilItIdentifiesAndAfterReset) {
  ControllerConfig cfg;
  cfg.position_control = false;
  cfg.dynamic_compensation = true;
  ControllerConfig ident = cfg;
  ident.frequency_identification = true;
  const auto& g = controller::NominalGeometry();
  DeflectionController a(cfg, g, nullptr), b(ident, g, nullptr);
  CraneState s;
  s.position = {0.395, 0.6151, 3.288};
  s.p_b = {10e5, 10e5, 10e5};
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.3e5);
  for (int pass = 0; pass < 2; ++pass) {
    // Quiet: the two controllers command the same, bit for bit.
    for (int k = 0; k < 500; ++k) {
      s.time = k * 0.01;
      s.p_a = {130e5 + noise(rng), 116e5, 1e5};
      const auto& oa = a.Step(s);
      const auto& ob = b.Step(s);
      ASSERT_EQ(oa.omega_f, kPrior);
      ASSERT_EQ(ob.omega_f, kPrior);
      ASSERT_EQ(oa.command.u[0], ob.command.u[0]) << k;
    }
    // Ringing at 6.3 rad/s: only the identifying controller moves its centre there.
    for (int k = 500; k < 2000; ++k) {
      s.time = k * 0.01;
      s.p_a[0] = 130e5 + 10e5 * std::sin(6.3 * (s.time - 5.0)) + noise(rng);
      a.Step(s);
      b.Step(s);
    }
    EXPECT_EQ(a.Step(s).omega_f, kPrior);
    EXPECT_NEAR(b.Step(s).omega_f, 6.3, 0.015 * 6.3);
    EXPECT_GT(b.Step(s).frequency_updates, 0);
    a.Reset();
    b.Reset();
  }
}

Network SmallNetwork() {
  Network n;
  for (int j = 0; j < kHidden; ++j) {
    for (int k = 0; k < kInputs; ++k) n.w_h(j, k) = 0.1 * (j + 1) - 0.2 * k;
    n.b_h(j) = 0.05 * j - 0.2;
    n.w_y(0, j) = 0.3 - 0.05 * j;
    n.w_y(1, j) = -0.1 + 0.02 * j;
  }
  n.b_y << 0.1, -0.2;
  n.x_min << 0.3, 0.5, 2.0;
  n.x_max << 0.6, 0.7, 4.5;
  n.y_min << -0.06, -0.15;
  n.y_max << 0.07, -0.04;
  return n;
}

TEST(Estimator, ForwardPassIsTheHandComputedNetwork) {
  const Network n = SmallNetwork();
  const double x[3] = {0.45, 0.61, 3.3};
  // Eq. 30-39 written out with scalars.
  double sx[3], h[kHidden], out[2];
  for (int k = 0; k < 3; ++k) sx[k] = (x[k] - n.x_min(k)) * (1.0 - -1.0) / (n.x_max(k) - n.x_min(k)) + -1.0;
  for (int j = 0; j < kHidden; ++j) {
    double z = n.b_h(j);
    for (int k = 0; k < 3; ++k) z += n.w_h(j, k) * sx[k];
    h[j] = std::tanh(z);
  }
  for (int o = 0; o < 2; ++o) {
    double z = n.b_y(o);
    for (int j = 0; j < kHidden; ++j) z += n.w_y(o, j) * h[j];
    const double y = std::tanh(z);
    out[o] = (y - -1.0) * (n.y_max(o) - n.y_min(o)) / (1.0 - -1.0) + n.y_min(o);
  }
  const DeflectionEstimator e(n, {});
  const Eigen::Vector2d d = e.Estimate({x[0], x[1], x[2]});
  EXPECT_NEAR(d(0), out[0], 1e-15);
  EXPECT_NEAR(d(1), out[1], 1e-15);
  // One value worked by hand: x at the middle of every range gives s_x = 0,
  // so h = tanh(b_h) and the rest follows.
  double z0 = n.b_y(0);
  for (int j = 0; j < kHidden; ++j) z0 += n.w_y(0, j) * std::tanh(0.05 * j - 0.2);
  const double mid = (std::tanh(z0) + 1.0) / 2.0 * 0.13 - 0.06;
  EXPECT_NEAR(e.Estimate(0.5 * (n.x_min + n.x_max))(0), mid, 1e-15);
}

std::vector<Sample> Synthetic(int n, unsigned seed) {
  std::vector<Sample> s;
  std::srand(seed);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x(0.3 + 0.3 * (std::rand() % 1000) / 1000.0, 0.5 + 0.2 * (std::rand() % 1000) / 1000.0,
                            2.0 + 2.5 * (std::rand() % 1000) / 1000.0);
    // A smooth deflection field like the crane's: grows with x_t, turns with the boom angles.
    const double dz = -0.02 - 0.02 * (x(2) - 2.0) * (x(2) - 2.0) * (1.0 + 0.5 * (x(0) - 0.45));
    const double dx = 0.3 * dz * std::sin(3.0 * (x(0) - 0.45) - 2.0 * (x(1) - 0.6));
    s.push_back({x, {dx, dz}});
  }
  return s;
}

TEST(Training, CostGradientMatchesFiniteDifferences) {
  const auto pts = Synthetic(40, 5);
  Network n = SmallNetwork();
  const double lambda = 1e-2;
  const Eigen::VectorXd g = CostGradient(n, pts, lambda);
  const Eigen::VectorXd p = Pack(n);
  for (int i = 0; i < kParameters; ++i) {
    Network a = n, b = n;
    Eigen::VectorXd pa = p, pb = p;
    const double h = 1e-6;
    pa(i) += h;
    pb(i) -= h;
    Unpack(pa, a);
    Unpack(pb, b);
    const double fd = (Cost(a, pts, lambda) - Cost(b, pts, lambda)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-6 * std::max(1.0, std::abs(fd)) + 1e-9) << "parameter " << i;
  }
}

TEST(Training, BackpropStepIsEq45To51) {
  // With unit output scaling, eq. 45's dC/dy is the true gradient, so the
  // step is -eta (grad C / N) with eq. 51's extra -eta lambda W_h.
  auto pts = Synthetic(30, 7);
  Network n = SmallNetwork();
  n.y_min << -1.0, -1.0;
  n.y_max << 1.0, 1.0;
  const double eta = 0.5, lambda = 1e-3, N = pts.size();
  Network stepped = n;
  BackpropStep(stepped, pts, eta, lambda);
  Eigen::VectorXd expected = Pack(n) - eta * CostGradient(n, pts, 0.0) / N;
  for (int j = 0; j < kHidden * kInputs; ++j) expected(j) -= eta * lambda * Pack(n)(j);
  EXPECT_LT((Pack(stepped) - expected).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Training, BothMethodsFitASmoothField) {
  const auto train = Synthetic(200, 11), held = Synthetic(50, 13);
  double biggest = 0;
  for (const auto& s : train) biggest = std::max(biggest, s.delta.norm() * 1000.0);  // ~160 mm
  TrainingOptions lm;
  const auto a = Train(train, held, lm);
  TrainingOptions bp;
  bp.method = TrainingMethod::kBackprop;
  bp.iterations = 1;
  const auto untrained = Train(train, held, bp);
  bp.iterations = 5000;
  const auto b = Train(train, held, bp);
  std::printf("[ figures  ] held-out RMS: untrained %.2f mm, backprop (5000) %.2f mm, Levenberg-Marquardt %.3f mm"
              " (field up to %.0f mm)\n", untrained.info().held_out_rms_mm, b.info().held_out_rms_mm,
              a.info().held_out_rms_mm, biggest);
  EXPECT_LT(a.info().held_out_rms_mm, 0.02 * biggest) << "Levenberg-Marquardt within 2% of the field";
  EXPECT_LT(b.info().held_out_rms_mm, untrained.info().held_out_rms_mm / 3.0) << "backprop learns";
  EXPECT_LT(a.info().held_out_rms_mm, b.info().held_out_rms_mm);
  EXPECT_EQ(a.info().method, "levenberg-marquardt");
  EXPECT_EQ(b.info().method, "backprop");
}

class Files : public ::testing::Test {
 protected:
  std::string Path(const std::string& name) {
    const auto dir = std::filesystem::path(::testing::TempDir()) / "controller_files";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
  }
  std::string Write(const std::string& name, const std::string& text) {
    const auto p = Path(name);
    std::ofstream(p) << text;
    return p;
  }
  static std::string ErrorOf(const std::string& path) {
    try {
      DeflectionEstimator::Load(path);
    } catch (const crane::InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Files, WeightsRoundTripExactly) {
  const DeflectionEstimator e(SmallNetwork(), {"levenberg-marquardt", "c.csv", 581, 300, 60, 0.9, 2.1, 0.5, 40});
  const auto p = Path("w.json");
  e.Save(p);
  const auto back = DeflectionEstimator::Load(p);
  for (double xt : {2.0, 3.1, 4.4}) {
    const Eigen::Vector3d x(0.41, 0.63, xt);
    EXPECT_EQ(back.Estimate(x), e.Estimate(x));
  }
  EXPECT_EQ(back.info().held_out_rms_mm, 0.9);
  EXPECT_FALSE(std::filesystem::exists(p + ".tmp"));
}

TEST_F(Files, BadWeightsNameWhatIsWrong) {
  const std::string good = DeflectionEstimator(SmallNetwork(), {}).ToJson();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  EXPECT_NE(ErrorOf(Path("none.json")).find("cannot open"), std::string::npos);
  const auto p1 = Write("a.json", "{ not json");
  EXPECT_NE(ErrorOf(p1).find(p1 + ": not valid JSON"), std::string::npos) << ErrorOf(p1);
  const auto p2 = Write("b.json", with("\"version\": 2", "\"version\": 3"));
  EXPECT_NE(ErrorOf(p2).find("key 'version': this build reads versions 1 and 2, the file has 3"), std::string::npos)
      << ErrorOf(p2);
  const auto p3 = Write("c.json", with("\"hidden\": 10", "\"hidden\": 12"));
  EXPECT_NE(ErrorOf(p3).find("key 'hidden'"), std::string::npos) << ErrorOf(p3);
  const auto p4 = Write("d.json", with("\"b_y\"", "\"b_z\""));
  EXPECT_NE(ErrorOf(p4).find("key 'b_y': missing"), std::string::npos) << ErrorOf(p4);
  const auto p5 = Write("e.json", with("\"format\": \"crane-deflection-estimator\"", "\"format\": \"other\""));
  EXPECT_NE(ErrorOf(p5).find("key 'format'"), std::string::npos) << ErrorOf(p5);
  std::string s = good;
  s.replace(s.find("\"b_h\": ["), 8, "\"b_h\": [\"x\", ");
  const auto p6 = Write("f.json", s);
  EXPECT_NE(ErrorOf(p6).find("key 'b_h"), std::string::npos) << ErrorOf(p6);
}

// Found by fuzz/estimator_fuzz.cc: each of these escaped FromJson as a json
// exception (or, for the count, was undefined behaviour) instead of an
// InputError; version 4294967297 was read as version 1.
TEST_F(Files, FuzzFindingsAreInputErrors) {
  const std::string good = DeflectionEstimator(SmallNetwork(), {"lm", "c.csv", 581, 300, 60, 0.9, 2.1, 0.5, 40}).ToJson();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    const auto at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return s.replace(at, from.size(), to);
  };
  auto error = [](const std::string& text) {
    try {
      DeflectionEstimator::FromJson(text, "w.json");
    } catch (const crane::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(with("\"payload_kg\": 581", "\"payload_kg\": 5e400")).find("w.json: not valid JSON"), std::string::npos);
  EXPECT_NE(error(with("\"method\": \"lm\"", "\"method\": 7")).find("training: key 'method': expected a string"),
            std::string::npos);
  EXPECT_NE(error(with("\"payload_kg\": 581.0", "\"payload_kg\": \"heavy\"")).find("training: key 'payload_kg'"),
            std::string::npos);
  EXPECT_NE(error(with("\"training_points\": 300", "\"training_points\": 1e300")).find("key 'training_points'"),
            std::string::npos);
  EXPECT_NE(error(with("\"version\": 2", "\"version\": 4294967298")).find("key 'version'"), std::string::npos);
  EXPECT_NE(error(with("\"hidden\": 10", "\"hidden\": 4294967306")).find("key 'hidden'"), std::string::npos);
  // What loaded before still loads the same.
  EXPECT_EQ(DeflectionEstimator::FromJson(good, "w.json").info().training_points, 300);
  EXPECT_EQ(DeflectionEstimator::FromJson(with("\"training_points\": 300", "\"training_points\": 300.0"), "w.json")
                .info().training_points, 300);
}

// An ensemble's file keeps every member; the estimate is their mean; a
// version-1 file (one network, its weights at the top level) still loads.
TEST_F(Files, EnsembleRoundTripsAndVersionOneLoads) {
  Network a = SmallNetwork(), b = SmallNetwork();
  b.w_y *= -0.5;
  b.b_y(1) = 0.3;
  const DeflectionEstimator e(std::vector<Network>{a, b}, {"lm", "c.csv", 581, 300, 60, 0.9, 2.1, 0.5, 40, 2});
  const Eigen::Vector3d x(0.41, 0.63, 3.1);
  const Eigen::Vector2d mean = 0.5 * (DeflectionEstimator(a, {}).Estimate(x) + DeflectionEstimator(b, {}).Estimate(x));
  EXPECT_NEAR((e.Estimate(x) - mean).norm(), 0.0, 1e-15);
  EXPECT_GT((DeflectionEstimator(a, {}).Estimate(x) - mean).norm(), 1e-3);  // the members differ
  const auto p = Path("ensemble.json");
  e.Save(p);
  const auto back = DeflectionEstimator::Load(p);
  ASSERT_EQ(back.members().size(), 2u);
  EXPECT_EQ(back.Estimate(x), e.Estimate(x));
  EXPECT_EQ(back.info().members, 2);

  auto v1 = nlohmann::json::parse(DeflectionEstimator(a, {}).ToJson());
  for (const char* key : {"W_h", "b_h", "W_y", "b_y"}) v1[key] = v1["members"][0][key];
  v1.erase("members");
  v1["version"] = 1;
  const auto one = DeflectionEstimator::FromJson(v1.dump(), "v1.json");
  ASSERT_EQ(one.members().size(), 1u);
  EXPECT_EQ(one.Estimate(x), DeflectionEstimator(a, {}).Estimate(x));

  auto bad = nlohmann::json::parse(e.ToJson());
  bad["members"][1]["W_y"][0][3] = "x";
  try {
    DeflectionEstimator::FromJson(bad.dump(), "w.json");
    ADD_FAILURE() << "a bad member loaded";
  } catch (const crane::InputError& err) {
    EXPECT_NE(std::string(err.what()).find("w.json: members[1]: key 'W_y[0][3]'"), std::string::npos) << err.what();
  }
  bad["members"] = nlohmann::json::array();
  EXPECT_THROW(DeflectionEstimator::FromJson(bad.dump(), "w.json"), crane::InputError);
  Network other = SmallNetwork();
  other.x_max(2) += 1.0;
  EXPECT_THROW(DeflectionEstimator(std::vector<Network>{a, other}, {}), std::invalid_argument);
}

TEST_F(Files, CampaignRoundTripAndBadRowsNamed) {
  std::vector<Measurement> rows{{0, 0, 0.4, 0.6, 3.0, 7.0, 1.0, 100e5, 10e5}, {0, 581, 0.4, 0.6, 3.0, 6.99, 0.95, 150e5, 10e5},
                                {1, 0, 0.5, 0.6, 2.0, 6.0, 2.0, 90e5, 5e5}, {1, 581, 0.5, 0.6, 2.0, 5.995, 1.96, 130e5, 5e5}};
  const auto p = Path("c.csv");
  WriteCampaign(p, rows);
  const auto back = ReadCampaign(p);
  ASSERT_EQ(back.size(), 4u);
  const auto samples = DeflectionSamples(back, 581, p);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_NEAR(samples[0].delta(1), -0.05, 1e-9);
  EXPECT_NEAR(samples[1].delta(0), -0.005, 1e-9);
  EXPECT_NEAR(samples[0].p_load_loaded_bar, 150.0 - 0.609375 * 10.0, 1e-9);  // eq. 52
  auto error = [](const std::string& path) {
    try {
      DeflectionSamples(ReadCampaign(path), 581, path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string h = std::string(kCampaignHeader) + "\n";
  EXPECT_NE(error(Write("h.csv", "a,b\n")).find(":1: expected the header"), std::string::npos);
  EXPECT_NE(error(Write("n.csv", h + "0,0,0.4,0.6,3.0,7.0,1.0,1,1\n0,581,0.4,abc,3.0,7.0,1.0,1,1\n")).find(":3: column 'x_k_m': 'abc'"),
            std::string::npos);
  EXPECT_NE(error(Write("m.csv", h + "0,0,0.4,0.6,3.0,7.0\n")).find(":2: expected 9 columns"), std::string::npos);
  EXPECT_NE(error(Write("p.csv", h + "0,0,0.4,0.6,3.0,7.0,1.0,1,1\n")).find("pose 0 lacks its measurement with 581 kg"),
            std::string::npos);
}

TEST(Trajectory, SmoothSynchronizedQuintic) {
  const Vec3 a{0.395, 0.6151, 4.168}, b{0.4869, 0.6161, 2.015};
  const Vec3 vmax{1 / 30.16, 1 / 26.51, 1 / 3.7};
  const double T = Trajectory::Duration(a, b, vmax, 0.75);
  const Trajectory t(a, b, 1.0, T);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(t.Sample(0.0).position[i], a[i]);
    EXPECT_EQ(t.Sample(1.0 + T + 1.0).position[i], b[i]);
    EXPECT_EQ(t.Sample(1.0).velocity[i], 0.0);
    EXPECT_NEAR(t.Sample(1.0 + T / 2).position[i], 0.5 * (a[i] + b[i]), 1e-12);
    EXPECT_NEAR(std::abs(t.Sample(1.0 + T / 2).velocity[i]), 1.875 * std::abs(b[i] - a[i]) / T, 1e-12);
    EXPECT_LE(std::abs(t.Sample(1.0 + T / 2).velocity[i]), 0.75 * vmax[i] + 1e-12);
  }
  // The telescope (largest stroke over speed) sets the duration.
  EXPECT_NEAR(1.875 * 2.153 / T, 0.75 / 3.7, 1e-12);
}

TEST(StaticCompensator, MovesTheUnloadedTipByMinusTheEstimate) {
  // An estimator that says "0 in x, -50 mm in z" everywhere: all weights zero,
  // output range [-0.05, -0.05 + 1e-9] gives s_y at its mid-point.
  Network n;
  n.y_min << -1e-9, -0.05 - 1e-9;
  n.y_max << 1e-9, -0.05 + 1e-9;
  const DeflectionEstimator e(n, {});
  const auto& g = controller::NominalGeometry();
  const StaticCompensator c(g, e);
  const kinematics::CylinderPositions ref = controller::kLabPathEnd;
  const auto r = c.Modify(ref);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.modified.x_t, ref.x_t);
  const auto tip = *kinematics::TipOf(g, ref), aimed = *kinematics::TipOf(g, r.modified);
  EXPECT_NEAR(aimed.x - tip.x, 0.0, 1e-6);
  EXPECT_NEAR(aimed.z - tip.z, 0.05, 1e-6);
  // The paper's polynomials give nearly the same within their 0.42 mm.
  const StaticCompensator p(g, e, InverseActuator::kPolynomial);
  EXPECT_NEAR(p.Modify(ref).modified.x_m, r.modified.x_m, 1e-3);
}

// A cylinder behind a valve whose deadband is wider than the Table 6 value
// eq. 66 inverts: velocity = v_max * (the opening beyond the plant's
// deadband). The proportional loop stops short of its reference, by at most
// the error whose eq. 66 command just reaches the plant's deadband,
// (1.1 - 1) 0.24 / (1 - 0.24) / k_p = 2.1 mm; the integral action (not in
// the paper) closes the gap.
double SettledError(const std::array<double, 3>& ki, double plant_scale) {
  ControllerConfig cfg;
  cfg.ki = ki;
  DeflectionController c(cfg, nullptr);
  const double target = 0.45, v_max = 1.0 / 30.16;  // main cylinder, 1/k_ff of Table 7 [m/s]
  c.SetPath(Trajectory({0.40, 0.6151, 3.0}, {target, 0.6151, 3.0}, 0.0, 3.0));
  const Deadband plant{cfg.deadband[0].out * plant_scale, cfg.deadband[0].in * plant_scale, 0.0};
  CraneState s;
  s.position = {0.40, 0.6151, 3.0};
  for (int k = 0; k < 2500; ++k) {  // 3 s of path, 22 s of rest
    s.time = k * 0.01;
    const double u = c.Step(s).command.u[0];
    const double open = u > plant.out ? (u - plant.out) / (1 - plant.out) : u < plant.in ? (u - plant.in) / (1 + plant.in) : 0.0;
    s.position[0] += v_max * open * 0.01;
  }
  return target - s.position[0];
}

TEST(Controller, IntegralActionClosesTheGapAWiderDeadbandLeaves) {
  const double p_only = SettledError({0, 0, 0}, 1.1);
  const double with_i = SettledError({7.5, 10, 1}, 1.1);
  EXPECT_GT(p_only, 0.3e-3) << "a gap the proportional loop cannot close";
  EXPECT_LT(p_only, 0.1 * 0.24 / 0.76 / 15.0 + 1e-6);
  // The integral creeps (its rate is k_i times the error): after 22 s of rest
  // it has closed most of the gap, here 0.73 -> 0.11 mm.
  EXPECT_LT(std::abs(with_i), 0.2 * p_only) << "p only " << p_only;
  // With the deadband the controller assumes, both settle on the reference.
  EXPECT_LT(std::abs(SettledError({0, 0, 0}, 1.0)), 0.1e-3);
  EXPECT_LT(std::abs(SettledError({7.5, 10, 1}, 1.0)), 0.1e-3);
}

// The integral holds within its dead zone, and is reset when the cylinder
// crosses its reference: a valve opens sharply past its deadband, and an
// integral wound up while the cylinder crept would carry it on past.
TEST(Controller, IntegralHoldsInItsDeadzoneAndResetsWhenTheCylinderCrosses) {
  ControllerConfig cfg;
  cfg.ki = {15, 20, 2};
  cfg.integral_deadzone = 1e-5;
  DeflectionController c(cfg, nullptr);
  const std::array<double, 3> at{0.45, 0.6151, 3.0};
  c.SetPath(Trajectory(at, at, 0.0, 1.0));  // resting reference
  CraneState s;
  s.position = at;
  s.position[0] = at[0] - 1e-3;  // 1 mm short
  double u_fb = 0;
  for (int k = 0; k < 100; ++k) {
    s.time = k * 0.01;
    u_fb = c.Step(s).u_fb[0];
  }
  // 1 s of a 1 mm error: k_p e + k_i e t = 15e-3 + 15e-3 (the first step integrates too).
  EXPECT_NEAR(u_fb, 15.0 * 1e-3 + 15.0 * 1e-3 * 1.0, 1e-9);
  // Within the dead zone the integral holds what it has.
  s.position[0] = at[0] - 5e-6;
  s.time = 1.00;
  const double held = c.Step(s).u_fb[0] - 15.0 * 5e-6;
  s.time = 1.01;
  EXPECT_NEAR(c.Step(s).u_fb[0] - 15.0 * 5e-6, held, 1e-12);
  EXPECT_NEAR(held, 15e-3, 1e-9);
  // Past the reference: the integral is gone, only the proportional term is left.
  s.position[0] = at[0] + 0.5e-3;
  s.time = 1.02;
  EXPECT_NEAR(c.Step(s).u_fb[0], -15.0 * 0.5e-3, 1e-12);
  // And it integrates again from zero, the other way.
  s.time = 1.03;
  EXPECT_NEAR(c.Step(s).u_fb[0], -15.0 * 0.5e-3 - 15.0 * 0.5e-3 * 0.01, 1e-12);
}

// A payload model with p0 = 100 bar and p1 = 130 bar everywhere (581 kg).
PayloadModel FlatPayloadModel() {
  PayloadModel pm;
  pm.payload_kg = 581.0;
  pm.area_ratio = 0.609375;
  pm.x_max = Eigen::Vector3d(1, 1, 5);
  pm.unloaded(0) = 100.0;
  pm.loaded(0) = 130.0;
  return pm;
}

// HoldPayloadScale opens the adaptation's loop: the held scale is applied as given, whatever the
// estimate; NaN closes it again and the scale moves from there at payload_rate toward the target.
TEST(Controller, HoldPayloadScaleOpensTheAdaptationLoop) {
  // p_L 130 bar is 581 kg: target 1.
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = false;
  DeflectionController c(cfg, controller::NominalGeometry(), &e);
  c.SetPath(Trajectory({0.4869, 0.6161, 2.015}, {0.4869, 0.6161, 2.015}, 0.5, 1.0));
  CraneState s;
  s.position = {0.4869, 0.6161, 2.015};
  s.p_a = {130e5 + 0.609375 * 10e5, 116e5, 1e5};
  s.p_b = {10e5, 10e5, 10e5};
  double t = 0.0;
  auto step = [&]() {
    s.time = t;
    t += 0.01;
    return c.Step(s);
  };
  for (int k = 0; k < 300; ++k) step();  // rests: the scale is the target
  EXPECT_NEAR(step().payload_scale, 1.0, 1e-9);
  c.HoldPayloadScale(0.4);
  for (int k = 0; k < 100; ++k) EXPECT_EQ(step().payload_scale, 0.4);
  EXPECT_NEAR(step().payload_target, 1.0, 1e-9) << "the estimate goes on while the loop is open";
  c.HoldPayloadScale(NAN);
  const double first = step().payload_scale;
  EXPECT_NEAR(first, 0.4 + cfg.payload_rate * kControlPeriod, 1e-12) << "from the held scale, rate-limited";
  for (int k = 0; k < 700; ++k) step();
  EXPECT_NEAR(step().payload_scale, 1.0, 1e-9);
}

// The stiffness adaptation (beyond the paper, docs/controller.md "Drift after calibration"): a
// load pressure ringing in the excitation window at a frequency whose square is 1 / 1.1 of the
// calibration's (the mode's compliance +10%, half of which is static: static_share 0.5) scales the
// static compensation's estimate by (1.1 - 0.5) / 0.5 = 1.2; the same
// frequency shift from a heavier payload (the mode's mass, not its compliance) scales it by 1; no
// ringing leaves the estimator as trained. Within the window nothing else acts: the static
// compensation is not faded in, u_comp is 0, and the main valve gets its pulse.
TEST(Controller, StiffnessAdaptationScalesTheEstimateByTheIdentifiedCompliance) {
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  const kinematics::CylinderPositions x{0.4869, 0.6161, 2.015};
  const double prior = EstimatedTipFrequency(x.x_t);
  ControllerConfig cfg;
  cfg.static_compensation = true;
  cfg.dynamic_compensation = true;
  cfg.stiffness.enabled = true;
  cfg.stiffness.reference_ratio = 0.97;  // the calibrated crane rang at 0.97 x eq. 54
  cfg.stiffness.structure_mass_kg = 1000.0;
  cfg.stiffness.static_share = 0.5;
  ControllerConfig plain = cfg;
  plain.stiffness.enabled = false;
  // Runs `adapted` and `plain` side by side for 9 s on p_L = 100 + 30 m / 581 bar (FlatPayloadModel)
  // plus, from 1 s, a ringing of 8 bar at omega (zeta 0.03; none if omega is 0). Returns the
  // adapted controller's last output; `ratio` the plain one's estimate over the adapted one's.
  auto run = [&](double payload, double omega, double& ratio) {
    DeflectionController a(cfg, controller::NominalGeometry(), &e), b(plain, controller::NominalGeometry(), &e);
    a.SetPath(Trajectory({x.x_m, x.x_k, x.x_t}, {x.x_m, x.x_k, x.x_t}, 20.0, 1.0));
    b.SetPath(Trajectory({x.x_m, x.x_k, x.x_t}, {x.x_m, x.x_k, x.x_t}, 20.0, 1.0));
    CraneState s;
    s.position = {x.x_m, x.x_k, x.x_t};
    s.p_b = {10e5, 10e5, 10e5};
    ControllerOutput out;
    for (int k = 0; k < 900; ++k) {
      s.time = k * 0.01;
      const double t = s.time - 1.0;
      const double ring = omega > 0 && t > 0 ? 8.0 * std::exp(-0.03 * omega * t) * std::sin(omega * t) : 0.0;
      s.p_a = {(100.0 + 30.0 * payload / 581.0 + ring) * 1e5 + 0.609375 * 10e5, 116e5, 1e5};
      out = a.Step(s);
      const auto& o = b.Step(s);
      if (s.time < cfg.stiffness.window_s) {
        EXPECT_EQ(out.u_comp, 0.0) << s.time;
        EXPECT_EQ(out.modified_reference[0], out.reference[0]) << s.time;
        EXPECT_EQ(out.stiffness_scale, 1.0) << s.time;
      }
      if (s.time >= 0.5 && s.time < 0.6) EXPECT_GT(out.command.u[0], 0.5) << "the pulse";
      ratio = out.delta.y() / o.delta.y();
    }
    std::printf("[ figures  ] payload %.0f kg, omega %.4f: ratio %.5f (%d periods), scale %.5f\n", payload, omega,
                a.stiffness().ratio(), a.stiffness().periods(), out.stiffness_scale);
    return out;
  };
  double ratio = 0.0;
  // The mode's compliance +10% at the estimator's payload: omega^2 / 1.1.
  auto o = run(581.0, 0.97 * prior / std::sqrt(1.1), ratio);
  EXPECT_NEAR(o.stiffness_scale, 1.2, 0.01);
  EXPECT_NEAR(ratio, o.stiffness_scale, 1e-9) << "the estimate, as applied, carries the scale";
  EXPECT_NE(o.modified_reference[0], o.reference[0]) << "faded in after the window";
  // 700 kg on the calibrated compliance: omega^2 (1000 + 581) / (1000 + 700).
  o = run(700.0, 0.97 * prior * std::sqrt(1581.0 / 1700.0), ratio);
  EXPECT_NEAR(o.stiffness_scale, 1.0, 0.005);
  EXPECT_NEAR(o.payload_scale, 700.0 / 581.0, 1e-3);
  // Nothing rings: the estimator as trained, exactly.
  o = run(581.0, 0.0, ratio);
  EXPECT_EQ(o.stiffness_scale, 1.0);
  EXPECT_NEAR(ratio, 1.0, 1e-12);
}

// The dynamic compensator during a motion (beyond the paper, docs/controller.md "During the motion"):
// the load pressure follows the payload model's static load pressure as the telescope retracts, a
// ramp of r = -2 bar/s, plus a ringing at the bandpass centre. The paper's bandpass turns the ramp
// into a steady -2 r / omega_f, so u_comp = k_pL 2 r / omega_f... with the pressure model the ramp
// is gone and the ringing passes as before.
TEST(Controller, PressureModelTakesTheMotionsLoadPressureRampOutOfUComp) {
  PayloadModel pm = FlatPayloadModel();
  pm.loaded(3) = 20.0;  // p1 = 130 + 20 u_t bar: the static load pressure depends on the telescope
  const DeflectionEstimator e(SmallNetwork(), {}, pm);
  const double ratio = pm.area_ratio;
  auto run = [&](bool model, double ringing_bar) {
    ControllerConfig cfg;
    cfg.static_compensation = cfg.dynamic_compensation = true;
    cfg.payload_adaptation = false;  // scale 1: the model's p1
    cfg.dynamic_pressure_model = model;
    DeflectionController c(cfg, controller::NominalGeometry(), &e);
    // x_t 4.0 -> 2.0 m over 20 s at constant speed (0.1 m/s): u_t falls 0.04 per s, p1 0.8 bar/s.
    c.SetPath(Trajectory({0.45, 0.62, 4.0}, {0.45, 0.62, 4.0}, 0.0, 1.0));
    CraneState s;
    double worst = 0.0, mean = 0.0, expected = 0.0;
    const double r = -20.0 * 0.1 * 2.0 / (pm.x_max(2) - pm.x_min(2));  // dp1/dt [bar/s]: 20 bar per unit u_t
    int n = 0;
    for (int k = 0; k <= 1500; ++k) {
      s.time = k * 0.01;
      s.position = {0.45, 0.62, 4.0 - 0.1 * s.time};
      const double p_l = pm.LoadPressure({s.position[0], s.position[1], s.position[2]}, pm.payload_kg) +
                         ringing_bar * std::sin(6.0 * s.time);
      s.p_b = {10e5, 10e5, 10e5};
      s.p_a = {p_l * 1e5 + ratio * 10e5, 116e5, 1e5};
      const auto& o = c.Step(s);
      if (s.time >= 5.0) {
        worst = std::max(worst, std::abs(o.u_comp)), mean += o.u_comp, ++n;
        expected += -cfg.k_pl * 2.0 * r / o.omega_f;  // the steady bandpass of the ramp, at this omega_f
      }
    }
    return std::array<double, 3>{worst, mean / n, expected / n};
  };
  const auto paper = run(false, 0.0), ours = run(true, 0.0);
  // The paper's: the bandpass of a ramp settles to 2 r / omega_f (omega_f moves slowly with x_t).
  EXPECT_NEAR(paper[1], paper[2], 0.05 * std::abs(paper[2]));
  EXPECT_GT(paper[0], 2e-3);
  EXPECT_LT(ours[0], 1e-9) << "the model's own load pressure leaves no u_comp";
  // A ringing of 5 bar at 6 rad/s: the same u_comp with and without the model (it is linear).
  const auto paper_ring = run(false, 5.0), ours_ring = run(true, 5.0);
  EXPECT_GT(ours_ring[0], 0.05);
  EXPECT_NEAR(ours_ring[0], paper_ring[0], std::abs(paper[1]) + 1e-3);
}

TEST(Controller, StepAllocatesNothingAndBlocksSwitchIndependently) {
  const auto& g = controller::NominalGeometry();
  // A payload model, so that the adaptation's path runs too.
  const DeflectionEstimator e(SmallNetwork(), {}, FlatPayloadModel());
  ControllerConfig cfg;
  cfg.static_compensation = cfg.dynamic_compensation = true;
  ASSERT_TRUE(cfg.payload_adaptation) << "the default: its step allocates nothing either";
  cfg.frequency_identification = true;  // its step allocates nothing either
  DeflectionController c(cfg, g, &e);
  c.SetPath(Trajectory({0.395, 0.6151, 4.168}, {0.4869, 0.6161, 2.015}, 0.5, 20.0));
  CraneState s;
  s.position = {0.395, 0.6151, 4.168};
  s.p_a = {130e5, 116e5, 1e5};
  s.p_b = {10e5, 10e5, 10e5};
  const long before = g_allocations;
  for (int k = 0; k < 3000; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = c.Step(s);
    for (double u : o.command.u) ASSERT_TRUE(u >= -1.0 && u <= 1.0);
  }
  EXPECT_EQ(g_allocations - before, 0) << "allocations in 3000 steps";
  EXPECT_GT(c.Step(s).frequency_updates, 0) << "the identification's update path ran in those steps";

  // Everything off: nothing commanded.
  ControllerConfig off;
  off.position_control = false;
  DeflectionController quiet(off, g, nullptr);
  for (int k = 0; k < 100; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = quiet.Step(s);
    EXPECT_EQ(o.command.u[0], 0.0);
    EXPECT_EQ(o.command.u[1], 0.0);
    EXPECT_EQ(o.command.u[2], 0.0);
  }
  // Dynamic only: the main valve moves, the others do not.
  off.dynamic_compensation = true;
  DeflectionController dyn(off, g, nullptr);
  double most = 0;
  for (int k = 0; k < 300; ++k) {
    s.time = k * 0.01;
    s.p_a[0] = 130e5 + 5e5 * std::sin(7.0 * s.time);
    const auto& o = dyn.Step(s);
    most = std::max(most, std::abs(o.command.u[0]));
    EXPECT_EQ(o.command.u[1], 0.0);
    EXPECT_EQ(o.command.u[2], 0.0);
    EXPECT_EQ(o.u_ff[0], 0.0);
  }
  EXPECT_GT(most, 0.2);  // 5 bar at the centre frequency: k_pL 0.02 x 5 = 0.1 before eq. 66
  // Static compensation without an estimator is a setup error.
  ControllerConfig bad;
  bad.static_compensation = true;
  EXPECT_THROW(DeflectionController(bad, g, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace crane::controller
