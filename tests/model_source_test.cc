// Model overrides through mjSpec (sim/model_source.h): a typed value reaches
// the plugin bit for bit, a wrong instance or attribute is an error naming it,
// and a study compiles one model per distinct plant, shared.
#include <gtest/gtest.h>

#include <set>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/number.h"
#include "plugins/attributes.h"
#include "plugins/hydraulic_plugins.h"
#include "sim/model.h"
#include "sim/model_source.h"
#include "scenario/sweep.h"
#include "tests/test_files.h"

namespace crane::sim {
namespace {

const hydraulics::CylinderCircuitParams& MainCircuit(const mjModel* m, mjData* d) {
  const auto* p = plugins::CylinderCircuitOf(m, d, CraneModel(m).actuators()[0]);
  EXPECT_NE(p, nullptr);
  return *p;
}

TEST(ModelSource, AnOverrideReachesThePluginAsTheSameDouble) {
  const ModelSource source(DefaultModelPath());
  const double bulk = 1.2345678901234567e9;  // 17 digits: text would have to carry them all
  const auto over = source.Compile({{"main", {{"bulk_liquid", bulk}, {"coulomb", 3000.5}}}});
  const auto plain = source.Compile({});
  auto d_over = MakeData(over.get()), d_plain = MakeData(plain.get());
  EXPECT_EQ(MainCircuit(over.get(), d_over.get()).fluid.bulk_liquid, bulk);
  EXPECT_EQ(MainCircuit(over.get(), d_over.get()).cylinder.coulomb, 3000.5);
  EXPECT_EQ(MainCircuit(plain.get(), d_plain.get()).fluid.bulk_liquid, 1.6e9) << "the MJCF's value";
  // The other circuits keep the file's.
  const auto* knuckle = plugins::CylinderCircuitOf(over.get(), d_over.get(), CraneModel(over.get()).actuators()[1]);
  ASSERT_NE(knuckle, nullptr);
  EXPECT_EQ(knuckle->fluid.bulk_liquid, 1.6e9);
}

// A sweep's draw of model_overrides.bulk_modulus, from the sweep file to the plugin: the same double
// at every hop (no {:.12g} text between, which would round it).
TEST(ModelSource, ASweepsDrawReachesThePluginUnrounded) {
  const std::string d = test::Dir("model_source_sweep");
  test::Write(d, "base.yaml", "name: base\npath:\n  from: [0.395, 0.6151, 3.288]\n");
  const auto sweep =
      scenario::LoadSweepCases(test::Write(d, "s.yaml",
                                           "base: base.yaml\nrandom:\n  count: 2\n  seed: 9\n  keys:\n"
                                           "    model_overrides.bulk_modulus: {uniform: [1e9, 1.6e9]}\n"));
  const ModelSource source(DefaultModelPath());
  for (const auto& c : sweep.cases) {
    const double drawn = *ParseNumber(c.varied[0].second);
    ASSERT_NE(*ParseNumber(fmt::format("{:.12g}", drawn)), drawn) << c.id << ": a draw of more than 12 digits";
    const auto m = source.Compile(c.scenario.run.plugin_overrides);
    auto data = MakeData(m.get());
    EXPECT_EQ(MainCircuit(m.get(), data.get()).fluid.bulk_liquid, drawn) << c.id;
  }
}

TEST(ModelSource, AnOverrideIsCheckedAgainstTheAttributesRange) {
  const plugins::Range range{1e7, 5e9, false, false, "Pa"};
  EXPECT_EQ(plugins::attribute::Checked("instance 'main'", "bulk_liquid", 1.2e9, range), 1.2e9);
  try {
    plugins::attribute::Checked("instance 'main'", "bulk_liquid", -1.0, range);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "instance 'main': override of attribute 'bulk_liquid' = -1 is outside [1e+07, 5e+09] Pa"),
              std::string::npos)
        << e.what();
  }
}

TEST(ModelSource, AnUnknownInstanceOrAttributeNamesIt) {
  const ModelSource source(DefaultModelPath());
  auto error = [&](const PluginOverrides& o) {
    try {
      source.Compile(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error({{"mian", {{"bulk_liquid", 1e9}}}}).find("no plugin instance 'mian' to override"), std::string::npos);
  EXPECT_NE(error({{"main", {{"colour", 1.0}}}}).find("plugin instance 'main' has no attribute 'colour'"),
            std::string::npos);
  EXPECT_NE(error({{"main", {{"colour", 1.0}}}}).find("crane.xml"), std::string::npos) << "names the file";
}

TEST(ModelCache, TwoHundredCasesOfTenPlantsCompileTenModels) {
  ModelCache cache;
  std::vector<PluginOverrides> plants;
  for (int i = 0; i < 10; ++i) plants.push_back({{"main", {{"coulomb", 1000.0 + 100 * i}}}});
  const int before = ModelsCompiled();
  std::vector<std::set<const mjModel*>> seen(10);
  std::mutex mutex;
  std::vector<std::thread> workers;
  for (int w = 0; w < 2; ++w) {
    workers.emplace_back([&, w] {
      for (int c = w; c < 200; c += 2) {
        const auto m = cache.Get(DefaultModelPath(), plants[c % 10]);
        std::lock_guard<std::mutex> lock(mutex);
        seen[c % 10].insert(m.get());
      }
    });
  }
  for (auto& t : workers) t.join();
  EXPECT_EQ(ModelsCompiled() - before, 10);
  for (const auto& s : seen) EXPECT_EQ(s.size(), 1u) << "each plant's cases share one model";
  // Released, a plant compiles again when it is needed again.
  cache.Release(DefaultModelPath(), plants[0]);
  cache.Get(DefaultModelPath(), plants[0]);
  EXPECT_EQ(ModelsCompiled() - before, 11);
}

}  // namespace
}  // namespace crane::sim
