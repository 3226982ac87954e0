# Imported target mujoco::mujoco from the pinned wheel (unpacked by scripts/setup.sh
# into .deps/mujoco-<version>) or from -DMUJOCO_ROOT=<dir> (an official release
# tarball or another install with include/mujoco/mujoco.h and lib/libmujoco.so*).
# Configure fails with a clear message when nothing is found or when the headers
# and the library disagree on the version.

file(READ "${CMAKE_SOURCE_DIR}/cmake/mujoco.version" CRANE_MUJOCO_PINNED)
string(STRIP "${CRANE_MUJOCO_PINNED}" CRANE_MUJOCO_PINNED)

set(_crane_mujoco_default "${CMAKE_SOURCE_DIR}/.deps/mujoco-${CRANE_MUJOCO_PINNED}")
if(CRANE_PYTHON_PACKAGE)
  # The Python package links the libmujoco that `import mujoco` loads: the mujoco package's own folder (the
  # official wheel has include/mujoco/*.h and libmujoco.so.<version> there), installed by pip as a build
  # requirement of the pinned version (python/packaging/mujoco_pin.py).
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  execute_process(
    COMMAND "${Python_EXECUTABLE}" -c
            "import importlib.util as u; print(u.find_spec('mujoco').submodule_search_locations[0])"
    OUTPUT_VARIABLE _crane_mujoco_package OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc ERROR_QUIET)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${Python_EXECUTABLE} has no mujoco package: pip installs mujoco==${CRANE_MUJOCO_PINNED} "
                        "as a build requirement (pyproject.toml)")
  endif()
  # pip's build environment is a new temporary folder each time: its files are copied under the build folder,
  # only those that changed, so that a rebuild in the same build folder sees the same paths and dates.
  function(crane_stage_files from to)
    set(patterns ${ARGN})
    list(TRANSFORM patterns PREPEND "${from}/")
    file(GLOB_RECURSE files RELATIVE "${from}" ${patterns})
    foreach(f IN LISTS files)
      if(f MATCHES "__pycache__")
        continue()
      endif()
      get_filename_component(dir "${to}/${f}" DIRECTORY)
      file(MAKE_DIRECTORY "${dir}")
      file(COPY_FILE "${from}/${f}" "${to}/${f}" ONLY_IF_DIFFERENT)
    endforeach()
  endfunction()
  set(_crane_mujoco_default "${CMAKE_BINARY_DIR}/staged/mujoco")
  crane_stage_files("${_crane_mujoco_package}" "${_crane_mujoco_default}" "include/mujoco/*.h" "libmujoco.so.*")
  set(MUJOCO_ROOT "${_crane_mujoco_default}")
else()
  set(MUJOCO_ROOT "${_crane_mujoco_default}" CACHE PATH
      "MuJoCo install: a folder with include/mujoco/mujoco.h and lib/libmujoco.so*")
endif()

find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h PATHS "${MUJOCO_ROOT}/include" NO_DEFAULT_PATH)
find_library(MUJOCO_LIBRARY NAMES mujoco libmujoco.so.${CRANE_MUJOCO_PINNED}
             PATHS "${MUJOCO_ROOT}/lib" "${MUJOCO_ROOT}" NO_DEFAULT_PATH)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(FATAL_ERROR
    "MuJoCo not found under MUJOCO_ROOT=${MUJOCO_ROOT} "
    "(headers: ${MUJOCO_INCLUDE_DIR}, library: ${MUJOCO_LIBRARY}). "
    "Run scripts/setup.sh to fetch the pinned wheel (mujoco==${CRANE_MUJOCO_PINNED}), "
    "or pass -DMUJOCO_ROOT=<dir> pointing at a MuJoCo 3.x release.")
endif()
if(NOT EXISTS "${MUJOCO_INCLUDE_DIR}/mujoco/mjplugin.h")
  message(FATAL_ERROR "MuJoCo at ${MUJOCO_ROOT} has no mjplugin.h: the engine-plugin API (MuJoCo 3.x) is required.")
endif()

file(STRINGS "${MUJOCO_INCLUDE_DIR}/mujoco/mujoco.h" _hdr REGEX "#define mjVERSION_HEADER [0-9]+")
string(REGEX REPLACE ".*mjVERSION_HEADER ([0-9]+).*" "\\1" MUJOCO_HEADER_VERSION "${_hdr}")

# Ask the library itself: compile, link and run a probe against the found pair.
set(_probe_dir "${CMAKE_BINARY_DIR}/mujoco_probe")
get_filename_component(_probe_lib_dir "${MUJOCO_LIBRARY}" DIRECTORY)  # lib/ of a release, the package folder of a wheel
file(WRITE "${_probe_dir}/probe.c"
  "#include <stdio.h>\n#include <mujoco/mujoco.h>\nint main(void){printf(\"%d\", mj_version());return 0;}\n")
try_run(_run_rc _compile_ok "${_probe_dir}/build" "${_probe_dir}/probe.c"
        CMAKE_FLAGS "-DINCLUDE_DIRECTORIES=${MUJOCO_INCLUDE_DIR}"
        LINK_LIBRARIES "${MUJOCO_LIBRARY}" -Wl,-rpath,${_probe_lib_dir}
        COMPILE_OUTPUT_VARIABLE _compile_out RUN_OUTPUT_VARIABLE MUJOCO_LIBRARY_VERSION)
if(NOT _compile_ok OR NOT _run_rc EQUAL 0)
  message(FATAL_ERROR "Could not build and run a MuJoCo probe against ${MUJOCO_LIBRARY}:\n${_compile_out}")
endif()
if(NOT MUJOCO_LIBRARY_VERSION STREQUAL MUJOCO_HEADER_VERSION)
  message(FATAL_ERROR "MuJoCo headers (${MUJOCO_INCLUDE_DIR}, version ${MUJOCO_HEADER_VERSION}) and "
                      "library (${MUJOCO_LIBRARY}, version ${MUJOCO_LIBRARY_VERSION}) disagree.")
endif()
math(EXPR _major "${MUJOCO_LIBRARY_VERSION} / 1000000")
math(EXPR _minor "(${MUJOCO_LIBRARY_VERSION} / 1000) % 1000")
math(EXPR _patch "${MUJOCO_LIBRARY_VERSION} % 1000")
set(MUJOCO_VERSION "${_major}.${_minor}.${_patch}")
if(_major LESS 3)
  message(FATAL_ERROR "MuJoCo ${MUJOCO_VERSION} at ${MUJOCO_ROOT}: version 3.x is required (plugin API).")
endif()
if(NOT MUJOCO_VERSION STREQUAL CRANE_MUJOCO_PINNED AND CRANE_PYTHON_PACKAGE)
  message(FATAL_ERROR "MuJoCo ${MUJOCO_VERSION} at ${MUJOCO_ROOT}: the Python package is built against the pinned "
                      "${CRANE_MUJOCO_PINNED} (cmake/mujoco.version) only, the version its users' mujoco must have.")
elseif(NOT MUJOCO_VERSION STREQUAL CRANE_MUJOCO_PINNED)
  message(WARNING "Using MuJoCo ${MUJOCO_VERSION}; the project is pinned to and tested with ${CRANE_MUJOCO_PINNED}.")
endif()
message(STATUS "MuJoCo ${MUJOCO_VERSION}: ${MUJOCO_LIBRARY}")

add_library(mujoco::mujoco SHARED IMPORTED GLOBAL)
set_target_properties(mujoco::mujoco PROPERTIES
  IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
  INTERFACE_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")
get_filename_component(MUJOCO_LIBRARY_DIR "${MUJOCO_LIBRARY}" DIRECTORY)
set(MUJOCO_PLUGIN_DIR "${MUJOCO_ROOT}/plugin")
