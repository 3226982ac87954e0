# crane::realtime: pacing a loop against the wall clock, priority, memory locking.
add_library(crane_realtime STATIC realtime.cc)
add_library(crane::realtime ALIAS crane_realtime)
target_include_directories(crane_realtime PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_realtime PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)

# crane::deploy: the 100 Hz loop against a CAN transport, and replay.
add_library(crane_deploy STATIC deploy.cc deploy_log.cc replay.cc)
add_library(crane::deploy ALIAS crane_deploy)
target_include_directories(crane_deploy PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_deploy PUBLIC crane::can crane::controller crane::realtime crane::scenario crane::metrics Threads::Threads
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
