// libcrane_plugins.so on its own: mj_loadPluginLibrary registers both plugins
// (this test links MuJoCo only, not the plugins), and the shipped crane then
// loads and runs.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

TEST(PluginLibrary, LoadsAndRegistersBothPlugins) {
  EXPECT_EQ(mjp_getPlugin("crane.cylinder", nullptr), nullptr);
  mj_loadPluginLibrary(CRANE_PLUGIN_LIBRARY);
  EXPECT_NE(mjp_getPlugin("crane.cylinder", nullptr), nullptr);
  EXPECT_NE(mjp_getPlugin("crane.telescope", nullptr), nullptr);

  char error[1024] = "";
  mjModel* m = mj_loadXML(CRANE_MJCF, nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  ASSERT_NE(d, nullptr);
  for (int i = 0; i < 100; ++i) mj_step(m, d);
  // With zero initial pressures the unheld crane sinks onto its oil: the
  // pressures rise from zero, and stay finite.
  const int s = mj_name2id(m, mjOBJ_SENSOR, "main_cylinder");
  ASSERT_GE(s, 0);
  EXPECT_GT(d->sensordata[m->sensor_adr[s] + 1], 1e5);
  EXPECT_TRUE(std::isfinite(d->qpos[0]));
  mj_deleteData(d);
  mj_deleteModel(m);
}
