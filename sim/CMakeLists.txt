# crane::sim: the MuJoCo crane (loading, pose assembly, measurements).
add_library(crane_sim STATIC model.cc analysis.cc hydraulic_analysis.cc sim_crane.cc experiment.cc campaign.cc paper_experiments.cc batch.cc)
add_library(crane::sim ALIAS crane_sim)
target_include_directories(crane_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(crane_sim PRIVATE CRANE_MJCF_DIR="${CRANE_MJCF_DIR}" CRANE_DATA_DIR="${CRANE_DATA_DIR}"
                           CRANE_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios")
target_link_libraries(crane_sim PUBLIC crane::kinematics crane::controller crane::scenario crane::plugins mujoco::mujoco Eigen3::Eigen
                      nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt yaml-cpp Threads::Threads crane_warnings)
