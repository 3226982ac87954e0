# crane::sim: the MuJoCo crane (loading, pose assembly, measurements).
add_library(crane_sim STATIC model.cc analysis.cc hydraulic_analysis.cc)
add_library(crane::sim ALIAS crane_sim)
target_include_directories(crane_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(crane_sim PRIVATE CRANE_MJCF_DIR="${CRANE_MJCF_DIR}")
target_link_libraries(crane_sim PUBLIC crane::kinematics crane::plugins mujoco::mujoco Eigen3::Eigen
                      PRIVATE fmt::fmt crane_warnings)
