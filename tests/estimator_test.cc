// The deflection estimator against hand-computed cases (no MuJoCo): the forward pass, its
// training (eq. 45-51), and its files (weights, ensembles, campaigns) read strictly.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "controller/estimator/campaign_file.h"
#include "controller/estimator/estimator.h"
#include "controller/estimator/training.h"
#include "tests/small_network.h"
#include "tests/test_files.h"

namespace crane::controller {
namespace {

using test::SmallNetwork;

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
  void SetUp() override { dir_ = crane::test::Dir("controller_files"); }
  std::string Path(const std::string& name) const { return dir_ + "/" + name; }
  std::string Write(const std::string& name, const std::string& text) const {
    return crane::test::Write(dir_, name, text);
  }
  static std::string ErrorOf(const std::string& path) {
    try {
      DeflectionEstimator::Load(path);
    } catch (const crane::InputError& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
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
  const std::string good =
      DeflectionEstimator(SmallNetwork(), {"lm", "c.csv", 581, 300, 60, 0.9, 2.1, 0.5, 40}).ToJson();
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
  EXPECT_NE(error(with("\"payload_kg\": 581", "\"payload_kg\": 5e400")).find("w.json: not valid JSON"),
            std::string::npos);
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
  std::vector<Measurement> rows{{0, 0, 0.4, 0.6, 3.0, 7.0, 1.0, 100e5, 10e5},
                                {0, 581, 0.4, 0.6, 3.0, 6.99, 0.95, 150e5, 10e5},
                                {1, 0, 0.5, 0.6, 2.0, 6.0, 2.0, 90e5, 5e5},
                                {1, 581, 0.5, 0.6, 2.0, 5.995, 1.96, 130e5, 5e5}};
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
  EXPECT_NE(error(Write("n.csv", h + "0,0,0.4,0.6,3.0,7.0,1.0,1,1\n0,581,0.4,abc,3.0,7.0,1.0,1,1\n"))
                .find(":3: column 'x_k_m': 'abc'"),
            std::string::npos);
  EXPECT_NE(error(Write("m.csv", h + "0,0,0.4,0.6,3.0,7.0\n")).find(":2: expected 9 columns"), std::string::npos);
  EXPECT_NE(error(Write("p.csv", h + "0,0,0.4,0.6,3.0,7.0,1.0,1,1\n")).find("pose 0 lacks its measurement with 581 kg"),
            std::string::npos);
}

}  // namespace
}  // namespace crane::controller
