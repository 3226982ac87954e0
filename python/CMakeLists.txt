# The Python package crane_mujoco (CRANE_PYTHON_PACKAGE, pyproject.toml; docs/python.md), installed by
# scikit-build-core into the wheel's crane_mujoco/:
#   __init__.py, view.py           the package (python/crane_mujoco/)
#   _core.<abi>.so                 the bindings (python/bindings/core.cc)
#   libcrane_plugins.so            the plugins, for mujoco.mj_loadPluginLibrary; _core links this one library
#                                  instead of its own copy of the plugins (one registration in the process)
#   mjcf/ data/ scenarios/ sweeps/ the shipped files (core::SetShareDir names the package's folder)
#   mujoco.version                 the pin (cmake/mujoco.version), which __init__ checks `import mujoco` against
# Both libraries find libmujoco.so.<version> in the mujoco package beside this one (RPATH $ORIGIN/../mujoco).
if(NOT CRANE_PYTHON_PACKAGE)
  return()
endif()

# nanobind from the build requirement, staged under the build folder (see crane_stage_files in cmake/MuJoCo.cmake).
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir OUTPUT_VARIABLE _nb_cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "${Python_EXECUTABLE} has no nanobind: pip installs it as a build requirement (pyproject.toml)")
endif()
get_filename_component(_nb_package "${_nb_cmake_dir}" DIRECTORY)
crane_stage_files("${_nb_package}" "${CMAKE_BINARY_DIR}/staged/nanobind" "*")
find_package(nanobind CONFIG REQUIRED PATHS "${CMAKE_BINARY_DIR}/staged/nanobind/cmake" NO_DEFAULT_PATH)

# One copy of the plugins in the process: here crane::plugins (crane_plugins_static, which sim links) is
# libcrane_plugins.so, the library mujoco.mj_loadPluginLibrary loads, not a static copy of its code that would
# register the plugins a second time and hold cylinders of instances it did not create.
set_property(TARGET crane_plugins_static PROPERTY SOURCES "${CMAKE_CURRENT_SOURCE_DIR}/bindings/no_plugins.cc")
target_link_libraries(crane_plugins_static PUBLIC crane_plugins)

nanobind_add_module(_core NB_STATIC bindings/core.cc "${PROJECT_SOURCE_DIR}/renders/palette.cc")  # the palette only: no renderer
target_link_libraries(_core PRIVATE crane::studies crane::sim crane::scenario crane::controller crane::core
                      nlohmann_json::nlohmann_json fmt::fmt crane_warnings)
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN;$ORIGIN/../mujoco")
set_target_properties(crane_plugins PROPERTIES INSTALL_RPATH "$ORIGIN/../mujoco")

set(_package crane_mujoco)
install(TARGETS _core crane_plugins LIBRARY DESTINATION ${_package})
file(GLOB _python_files CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/crane_mujoco/*.py")
install(FILES ${_python_files} DESTINATION ${_package})
install(FILES "${PROJECT_SOURCE_DIR}/cmake/mujoco.version" DESTINATION ${_package})
foreach(dir IN LISTS CRANE_SHARE_DIRS)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${dir}/" DESTINATION "${_package}/${dir}")
endforeach()
