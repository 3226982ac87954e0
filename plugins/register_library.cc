// Entry point of libcrane_plugins.so for mj_loadPluginLibrary (and MuJoCo's
// simulate, which loads every library in its plugin folder).
#include <mujoco/mjplugin.h>

#include "plugins/hydraulic_plugins.h"

mjPLUGIN_LIB_INIT(crane_hydraulics) { crane::plugins::RegisterHydraulicPlugins(); }
