// The estimator's training repeats: the same campaign gives the same
// estimator quality whatever the seed (issue 23). One network from one seed
// lands in one of many local minima; the ensemble's mean does not depend on
// which.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "controller/estimator/campaign_file.h"
#include "controller/estimator/training.h"
#include "core/install_paths.h"

namespace crane::controller {
namespace {

struct Spread {
  double lo = 1e9, hi = 0, worst_max = 0;
  double Percent() const { return 100.0 * (hi - lo) / lo; }
};

Spread OverSeeds(const std::vector<Sample>& train, const std::vector<Sample>& held, int members, int seeds) {
  Spread s;
  for (int seed = 1; seed <= seeds; ++seed) {
    TrainingOptions o;
    o.members = members;
    o.seed = static_cast<unsigned>(seed);
    const auto e = Train(train, held, o);
    s.lo = std::min(s.lo, e.info().held_out_rms_mm);
    s.hi = std::max(s.hi, e.info().held_out_rms_mm);
    s.worst_max = std::max(s.worst_max, e.info().held_out_max_mm);
  }
  return s;
}

// On the shipped campaign (crane train's split): single networks spread by
// more than 10% of held-out RMS over six seeds; the shipped ensemble of 32
// stays within 5% over three.
TEST(Training, TheEnsembleRepeatsOverSeedsWhereOneNetworkDoesNot) {
  std::vector<Sample> train, held;
  const std::string csv = core::SharePath("data/campaign_581kg.csv");
  SplitHeldOut(DeflectionSamples(ReadCampaign(csv), kNominalPayloadKg, csv), 7, train, held);
  const Spread one = OverSeeds(train, held, 1, 6);
  const Spread ensemble = OverSeeds(train, held, TrainingOptions{}.members, 3);
  std::printf("[ figures  ] held-out RMS over seeds: one network %.3f-%.3f mm (%.1f%%, max %.2f mm); "
              "ensemble of %d %.3f-%.3f mm (%.1f%%, max %.2f mm)\n",
              one.lo, one.hi, one.Percent(), one.worst_max, TrainingOptions{}.members, ensemble.lo, ensemble.hi,
              ensemble.Percent(), ensemble.worst_max);
  EXPECT_GT(one.Percent(), 10.0);
  EXPECT_LT(ensemble.Percent(), 5.0);
  EXPECT_LT(ensemble.hi, one.hi);
  EXPECT_LT(ensemble.worst_max, one.worst_max * 1.05);
}

// The members come from their own seeds: the same estimator on one thread or two.
TEST(Training, TheEnsembleDoesNotDependOnTheThreads) {
  std::vector<Sample> train, held;
  const std::string csv = core::SharePath("data/campaign_581kg.csv");
  SplitHeldOut(DeflectionSamples(ReadCampaign(csv), kNominalPayloadKg, csv), 7, train, held);
  train.resize(60);
  TrainingOptions o;
  o.members = 4;
  o.iterations = 40;
  o.jobs = 1;
  const auto a = Train(train, held, o);
  o.jobs = 2;
  const auto b = Train(train, held, o);
  ASSERT_EQ(a.members().size(), 4u);
  for (const auto& s : held) EXPECT_EQ(a.Estimate(s.x), b.Estimate(s.x));
  EXPECT_NE(a.members()[0].w_h, a.members()[1].w_h);  // each member its own initial weights
}

}  // namespace
}  // namespace crane::controller
