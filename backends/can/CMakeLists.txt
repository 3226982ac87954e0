# crane::can: the bus protocol. The pack/unpack code is generated from
# crane.dbc at build time by cantools (installed into .deps/python by
# scripts/setup.sh); codec.cc adds the counters, checksums and checks.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(CRANE_CANTOOLS_PATH "${PROJECT_SOURCE_DIR}/.deps/python" CACHE PATH "Where cantools is installed")
set(gen "${CMAKE_CURRENT_BINARY_DIR}/generated")
add_custom_command(
  OUTPUT "${gen}/crane_can.c" "${gen}/crane_can.h"
  COMMAND ${CMAKE_COMMAND} -E make_directory "${gen}"
  COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${CRANE_CANTOOLS_PATH}"
          ${Python3_EXECUTABLE} -m cantools generate_c_source "${CMAKE_CURRENT_SOURCE_DIR}/crane.dbc"
          --database-name crane_can -o "${gen}"
  DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/crane.dbc"
  COMMENT "cantools: generating the CAN codec from crane.dbc"
  VERBATIM)
add_library(crane_can STATIC codec.cc candump.cc transport.cc can_crane.cc fault_proxy.cc "${gen}/crane_can.c")
add_library(crane::can ALIAS crane_can)
target_include_directories(crane_can PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> PRIVATE "${gen}")
target_link_libraries(crane_can PUBLIC crane::interface PRIVATE fmt::fmt)
set_source_files_properties("${gen}/crane_can.c" PROPERTIES COMPILE_OPTIONS "-w")
