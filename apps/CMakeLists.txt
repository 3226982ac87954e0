# The crane CLI: thin subcommands over the libraries.
add_executable(crane main.cc kinematics_cmd.cc model_check_cmd.cc experiment_cmd.cc calibrate_cmd.cc train_cmd.cc render_cmd.cc batch_cmd.cc deploy_cmd.cc)
target_include_directories(crane PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane PRIVATE crane::kinematics crane::controller crane::sim crane::renders crane::deploy crane::ecu CLI11::CLI11 nlohmann_json::nlohmann_json
                      fmt::fmt crane_warnings)
set_target_properties(crane PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")
