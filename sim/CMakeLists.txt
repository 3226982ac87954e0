# crane::sim: the plant only: the MuJoCo crane (loading, the plant's geometry,
# pose assembly), the plant of a run from its spec, statics and modes, and the
# simulated crane behind the controller's interface.
add_library(crane_sim STATIC model.cc model_source.cc analysis.cc linearize.cc plant.cc sensors.cc sim_crane.cc)
add_library(crane::sim ALIAS crane_sim)
target_include_directories(crane_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
# crane::interface, not crane::controller: sim implements the interface and never uses the controller
# (the include rules' layering, checked on the link graph too by tests/include_rules.py); the
# controller's settings in a run's spec come with crane::scenario.
target_link_libraries(crane_sim PUBLIC crane::kinematics crane::interface crane::scenario crane::metrics crane::plugins
                      mujoco::mujoco Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
