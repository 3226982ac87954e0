// The installed MJCF crane on MuJoCo alone: mj_loadPluginLibrary registers
// crane.cylinder and crane.telescope from the installed libcrane_plugins.so.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>

int main() {
  mj_loadPluginLibrary(CRANE_PLUGIN_LIBRARY);
  if (!mjp_getPlugin("crane.cylinder", nullptr) || !mjp_getPlugin("crane.telescope", nullptr)) {
    return std::printf("plugin_consumer: %s registered no crane plugins\n", CRANE_PLUGIN_LIBRARY), 1;
  }
  char error[1024] = "";
  mjModel* m = mj_loadXML(CRANE_MJCF, nullptr, error, sizeof(error));
  if (!m) return std::printf("plugin_consumer: %s: %s\n", CRANE_MJCF, error), 1;
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 100; ++i) mj_step(m, d);
  const int s = mj_name2id(m, mjOBJ_SENSOR, "main_cylinder");
  const double p_a = s >= 0 ? d->sensordata[m->sensor_adr[s] + 1] : NAN;
  std::printf("plugin_consumer: MuJoCo %s, %d plugin instances, after %.2f s the main cylinder's p_a is %.1f bar\n",
              mj_versionString(), m->nplugin, d->time, p_a / 1e5);
  const bool ok = std::isfinite(p_a) && p_a > 1e5;
  mj_deleteData(d);
  mj_deleteModel(m);
  return ok ? 0 : 1;
}
