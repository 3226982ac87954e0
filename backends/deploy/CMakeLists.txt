# crane::deploy: the 100 Hz real-time loop against a CAN transport, and the
# virtual crane ECU.
add_library(crane_deploy STATIC realtime.cc deploy.cc replay.cc)
add_library(crane::deploy ALIAS crane_deploy)
target_include_directories(crane_deploy PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(crane_deploy PUBLIC crane::can crane::controller crane::sim Threads::Threads PRIVATE fmt::fmt crane_warnings)
