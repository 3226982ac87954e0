# crane::runtime: the 100 Hz loop against a CAN transport (the real-time and the synchronous mode), replay,
# the logging rings. No MuJoCo, GL or ffmpeg: it builds the crane computer's crane-deploy.
add_library(crane_runtime STATIC deploy.cc deploy_log.cc replay.cc)
add_library(crane::runtime ALIAS crane_runtime)
target_include_directories(crane_runtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_runtime PUBLIC crane::can crane::controller crane::scenario crane::metrics crane::core
                      Threads::Threads PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
