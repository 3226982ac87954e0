# crane::ecu: the virtual crane ECU (the simulated crane on a CAN transport).
add_library(crane_ecu STATIC ecu_sim.cc)
add_library(crane::ecu ALIAS crane_ecu)
target_include_directories(crane_ecu PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_ecu PUBLIC crane::sim crane::can crane::metrics crane::core
                      PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
