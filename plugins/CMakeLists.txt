# Hydraulic actuator plugins: a static library for the CLI and tests (which
# call RegisterHydraulicPlugins) and a shared library for mj_loadPluginLibrary.
set(CRANE_PLUGIN_SOURCES attributes.cc hydraulic_config.cc plant_linkage.cc hydraulic_plugins.cc)

if(CRANE_PYTHON_PACKAGE)
  # The Python package (python/CMakeLists.txt): one copy of the plugins in the process, the shared library that
  # mujoco.mj_loadPluginLibrary loads; what links crane::plugins links it (a static copy would register twice).
  add_library(crane_plugins_static INTERFACE)
  target_include_directories(crane_plugins_static INTERFACE ${PROJECT_SOURCE_DIR})
  target_link_libraries(crane_plugins_static INTERFACE crane_plugins mujoco::mujoco crane::core crane::hydraulics
                        crane::kinematics)
else()
  add_library(crane_plugins_static STATIC ${CRANE_PLUGIN_SOURCES})
  target_include_directories(crane_plugins_static PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(crane_plugins_static PUBLIC mujoco::mujoco crane::core crane::hydraulics crane::kinematics PRIVATE
                        fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
endif()
add_library(crane::plugins ALIAS crane_plugins_static)

add_library(crane_plugins SHARED register_library.cc ${CRANE_PLUGIN_SOURCES})
target_include_directories(crane_plugins PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_plugins PRIVATE mujoco::mujoco crane::hydraulics crane::kinematics fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
# Installed beside libmujoco.so (cmake/Install.cmake): it finds MuJoCo there.
set_target_properties(crane_plugins PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}" INSTALL_RPATH "$ORIGIN")
