cmake_minimum_required(VERSION 3.25)
project(crane VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CRANE_BUILD_TESTS "Build the test suite" ON)
option(CRANE_BUILD_BENCH "Build the Google Benchmark targets" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_library(crane_warnings INTERFACE)
target_compile_options(crane_warnings INTERFACE -Wall -Wextra -Wpedantic)

include(cmake/MuJoCo.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

# The shipped model, so that the CLI finds it from any working directory.
set(CRANE_MJCF_DIR "${CMAKE_SOURCE_DIR}/mjcf")
# The project's data: the campaign and the estimator weights trained from it.
set(CRANE_DATA_DIR "${CMAKE_SOURCE_DIR}/data")

add_subdirectory(controller)
add_subdirectory(hydraulics)
add_subdirectory(plugins)
add_subdirectory(sim)
add_subdirectory(renders)
add_subdirectory(backends/can)
add_subdirectory(backends/deploy)
add_subdirectory(ecu)
add_subdirectory(apps)
if(CRANE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CRANE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
