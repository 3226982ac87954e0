# crane::scenario: one run as a scenario describes it, the schema with its
# defaults (YAML in and out), the shipped data's paths. No MuJoCo: the deploy
# runtime reads scenarios too.
add_library(crane_scenario STATIC document.cc keys.cc run_spec.cc scenario.cc scenario_yaml.cc
            sweep.cc sweep_random.cc)
add_library(crane::scenario ALIAS crane_scenario)
target_include_directories(crane_scenario PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_scenario PUBLIC crane::controller crane::kinematics crane::core PRIVATE fmt::fmt yaml-cpp $<BUILD_INTERFACE:crane_warnings>)
