// The hydraulic plugins' registration: crane.cylinder (cylinder_plugin.cc) and crane.telescope
// (telescope_plugin.cc), once per process.
#include "plugins/hydraulic_plugins.h"

#include <mutex>

#include "plugins/actuator_plugin.h"

namespace crane::plugins {

void RegisterHydraulicPlugins() {
  static std::once_flag once;
  std::call_once(once, [] {
    detail::RegisterCylinderPlugin();
    detail::RegisterTelescopePlugin();
  });
}

}  // namespace crane::plugins
