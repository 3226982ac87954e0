find_package(benchmark REQUIRED)
add_executable(crane_bench crane_bench.cc)
target_include_directories(crane_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_bench PRIVATE crane::studies crane::sim crane::controller crane::kinematics crane::hydraulics benchmark::benchmark crane_warnings)
set_target_properties(crane_bench PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")
target_compile_definitions(crane_bench PRIVATE CRANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(render_bench render_bench.cc)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(render_bench PRIVATE crane::renders crane::sim benchmark::benchmark crane_warnings)
set_target_properties(render_bench PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")

# The damping fit alone (crane::metrics, no MuJoCo).
add_executable(damping_bench damping_bench.cc)
target_include_directories(damping_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(damping_bench PRIVATE crane::metrics benchmark::benchmark crane_warnings)
