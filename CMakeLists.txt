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
option(CRANE_BUILD_FUZZ "Build the libFuzzer targets and their short runs (needs clang; without it their tests fail)" ON)
# A target's build (docs/can.md, "Building for a target"): crane-deploy and the libraries it links, no MuJoCo,
# OSMesa, ffmpeg, tests or benchmarks; `cmake --install` puts them and their data under any prefix.
option(CRANE_RUNTIME_ONLY "Build only crane-deploy (the crane computer's program) and its install rules" OFF)
# The Python package's build (pyproject.toml, `pip install .`): the plugin library, the bindings and the libraries
# they link, against the mujoco Python package's own libmujoco; no CLI, renders, bus, tests or benchmarks.
option(CRANE_PYTHON_PACKAGE "Build only the Python package crane_mujoco (python/CMakeLists.txt)" OFF)

# ccache, when present and no launcher is set: a clean clone's build (CI, a helper's worktree, the wheel's build in
# build/python-wheel) reuses what another checkout on this machine compiled. CCACHE_BASEDIR makes the cached
# command lines relative to the source tree, so that the checkout's path does not enter the hash.
option(CRANE_CCACHE "Compile through ccache when it is installed" ON)
find_program(CRANE_CCACHE_PROGRAM ccache)
if(CRANE_CCACHE AND CRANE_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(crane_launcher "${CMAKE_COMMAND};-E;env;CCACHE_BASEDIR=${CMAKE_SOURCE_DIR};CCACHE_NOHASHDIR=1;${CRANE_CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${crane_launcher}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${crane_launcher}")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_library(crane_warnings INTERFACE)
target_compile_options(crane_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(NOT CRANE_RUNTIME_ONLY)
  include(cmake/MuJoCo.cmake)
endif()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

include(GNUInstallDirs)
# The shipped files: the model, the project's data (the campaign, the estimator weights trained from it), the
# scenarios and the sweeps. The programs find them in share/crane/ beside their bin/ (core/install_paths.h),
# installed or built: the build tree's share/crane/ links to the source tree's folders, so that nothing
# compiled into a program or a library names the source tree.
set(CRANE_SHARE_DIRS mjcf data scenarios sweeps)
file(MAKE_DIRECTORY "${CMAKE_BINARY_DIR}/share/crane")
foreach(dir IN LISTS CRANE_SHARE_DIRS)
  file(CREATE_LINK "${CMAKE_SOURCE_DIR}/${dir}" "${CMAKE_BINARY_DIR}/share/crane/${dir}" SYMBOLIC)
endforeach()
set(CRANE_MJCF_DIR "${CMAKE_SOURCE_DIR}/mjcf")  # for the tests

if(CRANE_PYTHON_PACKAGE)
  foreach(dir core kinematics metrics controller scenario hydraulics plugins sim studies python)
    add_subdirectory(${dir})
  endforeach()
  return()  # the package's files are installed by python/CMakeLists.txt, not cmake/Install.cmake
endif()

add_subdirectory(core)
add_subdirectory(kinematics)
add_subdirectory(metrics)
add_subdirectory(controller)
add_subdirectory(scenario)
if(NOT CRANE_RUNTIME_ONLY)
  add_subdirectory(hydraulics)
  add_subdirectory(plugins)
  add_subdirectory(sim)
  add_subdirectory(studies)
  add_subdirectory(renders)
endif()
add_subdirectory(backends/can)
add_subdirectory(runtime)
if(NOT CRANE_RUNTIME_ONLY)
  add_subdirectory(ecu)
endif()
add_subdirectory(apps)
# The CMake package: `cmake --install build --prefix DIR`, then find_package(crane CONFIG) (docs/install.md).
include(cmake/Install.cmake)
if(CRANE_RUNTIME_ONLY)
  return()  # no examples, tests, fuzz targets or benchmarks: they need MuJoCo or the workstation's CLI
endif()
if(CRANE_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(examples)
if(CRANE_BUILD_TESTS)
  add_subdirectory(tests)
  if(CRANE_BUILD_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()
if(CRANE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
