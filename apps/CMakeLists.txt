# The CLIs: thin subcommands over the libraries.
# The bus subcommands and the CLI's common ground, without MuJoCo.
add_library(crane_cli_base STATIC cli_base.cc deploy_cmd.cc)
target_include_directories(crane_cli_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_cli_base PUBLIC CLI11::CLI11 crane::runtime crane::scenario
                      PRIVATE fmt::fmt nlohmann_json::nlohmann_json crane_warnings)

# crane-deploy: the crane computer's program; links no MuJoCo, OpenGL or ffmpeg.
add_executable(crane-deploy crane_deploy_main.cc)
target_include_directories(crane-deploy PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane-deploy PRIVATE crane_cli_base crane_warnings)
# Both programs find the shipped files in share/crane/ beside their bin/ (core/install_paths.h; the data's
# install rules are in cmake/Install.cmake): the install can go anywhere and be moved.
install(TARGETS crane-deploy RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
if(CRANE_RUNTIME_ONLY)
  return()  # a target's build: not the workstation's CLI
endif()

# crane: the workstation's CLI (simulation, rendering, batches, and the bus).
add_executable(crane main.cc kinematics_cmd.cc model_check_cmd.cc experiment_cmd.cc run_cmd.cc calibrate_cmd.cc train_cmd.cc
               render_cmd.cc batch_cmd.cc ecu_cmd.cc stability_cmd.cc adaptation_cmd.cc)
target_include_directories(crane PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(crane PRIVATE crane_cli_base crane::kinematics crane::controller crane::sim crane::studies crane::renders
                      crane::runtime crane::ecu CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt crane_warnings)
# Built: MuJoCo in its wheel's folder; installed: the copy in <prefix>/lib (cmake/Install.cmake).
set_target_properties(crane PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS crane RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# crane --version: the project's version, and the commit of every build (cmake/GitCommit.cmake).
add_custom_target(crane_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.h
                          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
                  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.h)
add_dependencies(crane crane_git_commit)
target_include_directories(crane PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(crane PRIVATE CRANE_VERSION="${PROJECT_VERSION}")

# The bash completion, generated from the CLI's definition by the built program (crane completion);
# installed by cmake/Install.cmake.
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/crane.bash
                   COMMAND crane completion > ${CMAKE_CURRENT_BINARY_DIR}/crane.bash
                   DEPENDS crane COMMENT "bash completion of crane")
add_custom_target(crane_completion ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/crane.bash)
set(CRANE_BASH_COMPLETION ${CMAKE_CURRENT_BINARY_DIR}/crane.bash PARENT_SCOPE)
