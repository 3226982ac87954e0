# Hydraulic actuator plugins: a static library for the CLI and tests (which
# call RegisterHydraulicPlugins) and a shared library for mj_loadPluginLibrary
# (in the Python package's build, crane::plugins is the shared one: python/CMakeLists.txt).
set(CRANE_PLUGIN_SOURCES attributes.cc hydraulic_config.cc plant_linkage.cc actuator_plugin.cc cylinder_plugin.cc
                         telescope_plugin.cc hydraulic_plugins.cc)

add_library(crane_plugins_static STATIC ${CRANE_PLUGIN_SOURCES})
add_library(crane::plugins ALIAS crane_plugins_static)
target_include_directories(crane_plugins_static PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_plugins_static PUBLIC mujoco::mujoco crane::core crane::hydraulics crane::kinematics PRIVATE
                      fmt::fmt $<BUILD_INTERFACE:crane_warnings>)

add_library(crane_plugins SHARED register_library.cc ${CRANE_PLUGIN_SOURCES})
target_include_directories(crane_plugins PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_plugins PRIVATE mujoco::mujoco crane::hydraulics crane::kinematics fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
# Installed beside libmujoco.so (cmake/Install.cmake): it finds MuJoCo there.
set_target_properties(crane_plugins PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}" INSTALL_RPATH "$ORIGIN")
