# crane::core: what every layer shares (errors, atomic files, the number reader, the parallel loop, where
# the shipped files are, the pacer of a loop against the wall clock).
add_library(crane_core STATIC install_paths.cc pacer.cc)
add_library(crane::core ALIAS crane_core)
target_include_directories(crane_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_core PUBLIC Threads::Threads PRIVATE fmt::fmt $<BUILD_INTERFACE:crane_warnings>)
