# crane::hydraulics: fluid, valves, cylinders and circuits in plain C++ (no
# MuJoCo); the plugins in plugins/ wrap them (docs/model.md, "Hydraulics").
add_library(crane_hydraulics STATIC fluid.cc valve.cc circuit.cc)
add_library(crane::hydraulics ALIAS crane_hydraulics)
target_include_directories(crane_hydraulics PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_hydraulics PRIVATE $<BUILD_INTERFACE:crane_warnings>)
