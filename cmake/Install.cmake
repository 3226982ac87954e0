# The CMake package (issue 14 part 4): `cmake --install build --prefix DIR` puts
#   DIR/lib/                 the static libraries, libcrane_plugins.so and (not runtime-only) MuJoCo's libmujoco.so*
#   DIR/include/             the public headers under their folders ("controller/deflection_controller.h"), and mujoco/
#   DIR/share/crane/         mjcf/, data/, scenarios/
#   DIR/lib/cmake/crane/     craneConfig.cmake, craneConfigVersion.cmake, craneTargets*.cmake
# and find_package(crane CONFIG) gives crane::controller and the other targets below. Every path in
# the installed CMake files is relative to the install (moving DIR moves the package).
#
# MuJoCo is installed along (the library from the wheel in .deps or MUJOCO_ROOT, and its headers):
# the wheel's folder is no install a consumer can rely on, and a copy beside libcrane_plugins.so
# (RPATH $ORIGIN) keeps the install self-contained and relocatable. craneConfig.cmake makes
# mujoco::mujoco point at the copy unless the consumer already has a mujoco::mujoco target.
#
# With CRANE_RUNTIME_ONLY (a target's build) the package has the runtime targets only (core, io,
# kinematics, controller, scenario, can, realtime, deploy) and no MuJoCo; crane-deploy and its
# data keep their absolute install paths (apps/CMakeLists.txt).
include(CMakePackageConfigHelpers)

set(CRANE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/crane")
set(CRANE_INSTALL_PKGDATADIR "${CMAKE_INSTALL_DATADIR}/crane")

# target -> exported name (crane::<name>)
set(crane_export_targets
    crane_core:core crane_io:io crane_kinematics:kinematics crane_metrics:metrics crane_controller:controller crane_scenario:scenario
    crane_can:can crane_realtime:realtime crane_deploy:deploy)
set(crane_header_dirs core kinematics metrics controller scenario backends/can backends/deploy)
if(NOT CRANE_RUNTIME_ONLY)
  list(APPEND crane_export_targets crane_hydraulics:hydraulics crane_plugins_static:plugins crane_plugins:plugin_library
       crane_sim:sim crane_studies:studies crane_ecu:ecu)
  list(APPEND crane_header_dirs hydraulics plugins sim studies ecu)
endif()

set(crane_components)
set(crane_targets)
foreach(pair IN LISTS crane_export_targets)
  string(REPLACE ":" ";" pair "${pair}")
  list(GET pair 0 target)
  list(GET pair 1 name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  list(APPEND crane_targets ${target})
  list(APPEND crane_components ${name})
endforeach()

install(TARGETS ${crane_targets} EXPORT craneTargets
        ARCHIVE DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        LIBRARY DESTINATION "${CMAKE_INSTALL_LIBDIR}"
        INCLUDES DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
foreach(dir IN LISTS crane_header_dirs)
  get_filename_component(parent "${dir}" DIRECTORY)
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/${dir}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/${parent}"
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT craneTargets NAMESPACE crane:: DESTINATION "${CRANE_INSTALL_CMAKEDIR}")

if(NOT CRANE_RUNTIME_ONLY)
  file(REAL_PATH "${MUJOCO_LIBRARY}" _crane_mujoco_real)
  get_filename_component(CRANE_MUJOCO_LIBRARY_NAME "${_crane_mujoco_real}" NAME)
  install(DIRECTORY "${MUJOCO_LIBRARY_DIR}/" DESTINATION "${CMAKE_INSTALL_LIBDIR}"
          FILES_MATCHING PATTERN "libmujoco.so*")
  install(DIRECTORY "${MUJOCO_INCLUDE_DIR}/mujoco" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/mjcf/" DESTINATION "${CRANE_INSTALL_PKGDATADIR}/mjcf")
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/" DESTINATION "${CRANE_INSTALL_PKGDATADIR}/data")
  install(DIRECTORY "${PROJECT_SOURCE_DIR}/scenarios/" DESTINATION "${CRANE_INSTALL_PKGDATADIR}/scenarios")
endif()

if(CRANE_RUNTIME_ONLY)
  set(CRANE_CONFIG_DATA_DIR "${CRANE_DATA_DIR}")
  set(CRANE_CONFIG_SCENARIO_DIR "${CRANE_SCENARIO_DIR}")
else()
  set(CRANE_CONFIG_DATA_DIR "\${crane_PREFIX}/${CRANE_INSTALL_PKGDATADIR}/data")
  set(CRANE_CONFIG_SCENARIO_DIR "\${crane_PREFIX}/${CRANE_INSTALL_PKGDATADIR}/scenarios")
endif()
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/craneConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/package/craneConfig.cmake"
                              INSTALL_DESTINATION "${CRANE_INSTALL_CMAKEDIR}")
write_basic_package_version_file("${PROJECT_BINARY_DIR}/package/craneConfigVersion.cmake"
                                 VERSION "${PROJECT_VERSION}" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/package/craneConfig.cmake" "${PROJECT_BINARY_DIR}/package/craneConfigVersion.cmake"
        DESTINATION "${CRANE_INSTALL_CMAKEDIR}")
