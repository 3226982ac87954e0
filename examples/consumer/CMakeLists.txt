# A project of your own on an installed crane (docs/install.md, "Use it from your own CMake project"):
#   cmake --install build --prefix DIR
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=DIR && cmake --build consumer-build
# tests/package_test.sh does exactly this against a temporary install.
cmake_minimum_required(VERSION 3.25)
project(crane_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(crane 0.1 CONFIG REQUIRED)
message(STATUS "crane ${crane_VERSION} from ${crane_DIR}")

# The controller alone: no MuJoCo (what the crane's computer builds).
add_executable(controller_consumer controller_consumer.cc)
target_link_libraries(controller_consumer PRIVATE crane::controller)
target_compile_definitions(controller_consumer PRIVATE CRANE_WEIGHTS="${crane_DATA_DIR}/estimator_581kg.json")

if(NOT crane_RUNTIME_ONLY)
  # The installed MJCF with the installed plugin library, on MuJoCo alone (as MuJoCo's own tools load it).
  add_executable(plugin_consumer plugin_consumer.cc)
  target_link_libraries(plugin_consumer PRIVATE mujoco::mujoco)
  target_compile_definitions(plugin_consumer PRIVATE CRANE_MJCF="${crane_MJCF_DIR}/crane.xml"
                             CRANE_PLUGIN_LIBRARY="${crane_PLUGIN_LIBRARY}")
  # The simulated crane and the controller in lockstep (crane::sim registers the plugins itself).
  add_executable(sim_consumer sim_consumer.cc)
  target_link_libraries(sim_consumer PRIVATE crane::sim crane::controller)
  target_compile_definitions(sim_consumer PRIVATE CRANE_MJCF="${crane_MJCF_DIR}/crane.xml"
                             CRANE_SCENARIO="${crane_SCENARIO_DIR}/lab-path/compensated.yaml"
                             CRANE_WEIGHTS="${crane_DATA_DIR}/estimator_581kg.json")
endif()
