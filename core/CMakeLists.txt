# crane::core: what every layer shares (headers only: errors, atomic files, the number reader, the parallel loop).
add_library(crane_core INTERFACE)
add_library(crane::core ALIAS crane_core)
target_include_directories(crane_core INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(crane_core INTERFACE Threads::Threads)
