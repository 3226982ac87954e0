find_package(GTest REQUIRED)
include(GoogleTest)

set(CRANE_TEST_TMPDIR "${CMAKE_BINARY_DIR}/test-tmp/")
file(MAKE_DIRECTORY "${CRANE_TEST_TMPDIR}")

function(crane_test name)
  add_executable(${name} ${name}.cc)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE GTest::gtest_main crane_warnings ${ARGN})
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")
  # Each build tree its own temporary folder: two checkouts testing at once do not share files.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CRANE_TEST_TMPDIR}")
endfunction()

crane_test(kinematics_test crane::kinematics crane::controller)
crane_test(hydraulics_test crane::hydraulics)
crane_test(circuit_test crane::hydraulics)
crane_test(metrics_test crane::metrics)
crane_test(oscillation_test crane::metrics fmt::fmt)
crane_test(controller_test crane::controller)
crane_test(integral_test crane::controller)
crane_test(valve_edge_test crane::controller)
crane_test(path_test crane::controller)
crane_test(filter_test crane::controller)
crane_test(estimator_test crane::controller)
crane_test(training_test crane::controller crane::core)
crane_test(controller_config_test crane::controller)
crane_test(errors_test crane::core)
crane_test(install_paths_test crane::core)
crane_test(sim_model_test crane::sim)
crane_test(model_source_test crane::sim crane::plugins)
crane_test(plugin_test crane::studies crane::sim crane::plugins crane::hydraulics)
crane_test(plugin_attributes_test crane::sim crane::plugins)
crane_test(experiment_test crane::studies crane::sim crane::controller)
crane_test(slow_motion_test crane::studies crane::scenario crane::sim crane::controller)
crane_test(fade_in_edge_test crane::studies crane::scenario crane::sim crane::controller)
crane_test(drift_test crane::studies crane::sim crane::controller crane::scenario yaml-cpp)
crane_test(sensors_test crane::studies crane::sim crane::plugins yaml-cpp)
crane_test(lifecycle_test crane::sim crane::can crane::runtime)
crane_test(campaign_test crane::studies crane::sim crane::controller)
crane_test(self_calibration_test crane::studies crane::sim crane::controller)
crane_test(render_test crane::renders)
crane_test(scenario_keys_test crane::scenario yaml-cpp fmt::fmt)
crane_test(plots_test crane::renders)
crane_test(scenario_file_test crane::scenario fmt::fmt)
crane_test(sweep_test crane::studies crane::sim fmt::fmt)
target_compile_definitions(sweep_test PRIVATE CRANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
crane_test(sweep_random_test crane::studies crane::sim fmt::fmt)
crane_test(statistics_test crane::studies)
crane_test(batch_test crane::studies crane::sim fmt::fmt)
target_compile_definitions(batch_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>" CRANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(batch_test crane)
crane_test(verdict_test crane::studies crane::sim fmt::fmt yaml-cpp)
crane_test(adaptation_loop_test crane::studies crane::sim)
target_compile_definitions(verdict_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>")
add_dependencies(verdict_test crane)
crane_test(run_test nlohmann_json::nlohmann_json)
target_compile_definitions(run_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>")
add_dependencies(run_test crane)
crane_test(cli_conventions_test nlohmann_json::nlohmann_json)
target_compile_definitions(cli_conventions_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>" MUJOCO_VERSION="${MUJOCO_VERSION}"
                           CRANE_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_conventions_test crane)
crane_test(cli_test crane::controller crane::can crane::runtime fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(cli_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>" MUJOCO_VERSION="${MUJOCO_VERSION}"
                           CRANE_MJCF_DIR="${CRANE_MJCF_DIR}" CRANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(cli_test crane)
crane_test(replay_cli_test crane::controller crane::can crane::runtime fmt::fmt)
target_compile_definitions(replay_cli_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>")
add_dependencies(replay_cli_test crane)

# The shared plugin library, loaded the way MuJoCo's tools load it.
add_executable(plugin_library_test plugin_library_test.cc)
target_link_libraries(plugin_library_test PRIVATE GTest::gtest_main mujoco::mujoco crane_warnings)
target_compile_definitions(plugin_library_test PRIVATE CRANE_PLUGIN_LIBRARY="$<TARGET_FILE:crane_plugins>"
                           CRANE_MJCF="${CRANE_MJCF_DIR}/crane.xml")
set_target_properties(plugin_library_test PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")
add_dependencies(plugin_library_test crane_plugins)
gtest_discover_tests(plugin_library_test DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "TEST_TMPDIR=${CRANE_TEST_TMPDIR}")

# A single-node Slurm cluster in a temporary folder (fails, naming them, without Slurm's programs).
add_test(NAME Slurm.ArraySweepMergesToTheLocalTable
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR})
set_tests_properties(Slurm.ArraySweepMergesToTheLocalTable PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The CAN codec, and its frames checked against cantools.
add_executable(can_codec_test can_codec_test.cc)
target_include_directories(can_codec_test PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_codec_test PRIVATE GTest::gtest crane::can crane_warnings)
gtest_discover_tests(can_codec_test DISCOVERY_TIMEOUT 60)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME CanCodec.CantoolsReadsTheFrames
         COMMAND ${CMAKE_COMMAND} -E env "PYTHONPATH=${CRANE_CANTOOLS_PATH}"
                 ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/can_cantools_check.py
                 ${PROJECT_SOURCE_DIR}/backends/can/crane.dbc $<TARGET_FILE:can_codec_test>)

# The frame decoder under libFuzzer: fuzz/CMakeLists.txt, with the other fuzz targets.
crane_test(can_crane_test crane::can crane::runtime fmt::fmt)
crane_test(can_faults_test crane::can crane::runtime fmt::fmt)
crane_test(can_transport_test crane::can crane::runtime)

# Deployment end to end: deploy and ecu-sim as two processes over UDP on
# loopback (this kernel has no CAN), 8x real time.
add_test(NAME Deploy.TwoProcessesOverUdpMatchLockstep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:crane-deploy>)
set_tests_properties(Deploy.TwoProcessesOverUdpMatchLockstep PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Every way a deployment ends, deployed and replayed from its own log: the same end; signals in the waits; SIGKILL.
add_test(NAME Deploy.EveryEndReplaysTheSame
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deploy_ends_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR})
set_tests_properties(Deploy.EveryEndReplaysTheSame PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The deploy loop and the virtual ECU on two threads (sync mode): no allocation in the cycle.
crane_test(deploy_loop_test crane::runtime crane::ecu fmt::fmt)
# What a scenario may ask of the deployment (maxima, derived durations), the start path, log timestamps.
crane_test(deploy_config_test crane::runtime crane::scenario crane::can fmt::fmt)
# Every wait of the deployment ends at a signal (handshake, sync wait, pacer, final flush); the logs' writer.
crane_test(deploy_signal_test crane::runtime crane::can fmt::fmt)
# Replay's own stall check on synthetic real-time logs (4 periods late trips, 2 do not).
crane_test(replay_stall_test crane::runtime crane::scenario crane::can fmt::fmt)

# Faults injected between deploy and ecu-sim by crane can-proxy (sync mode: exact cycles).
add_test(NAME FaultInjection.EveryFaultNeutralWithinOneCycle
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR})
set_tests_properties(FaultInjection.EveryFaultNeutralWithinOneCycle PROPERTIES TIMEOUT 300)

# scripts/test.sh's check that every test ran (issue 19, part 7), against this ctest's own output.
add_test(NAME CI.CtestCheckNamesEveryTestThatDidNotRun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/ci_check_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_COMMAND} ${CMAKE_CTEST_COMMAND})
set_tests_properties(CI.CtestCheckNamesEveryTestThatDidNotRun PROPERTIES TIMEOUT 60)

# The layers' include and link rules (docs/layout.md, "Include rules"), and the check itself catching each kind of violation.
add_test(NAME Layout.IncludeRules COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.py ${PROJECT_SOURCE_DIR})
# The shape of every source file: lines <= 120 characters, files <= 420 lines (the guide's "about 400").
add_test(NAME Layout.SourceShape COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/source_shape.py ${PROJECT_SOURCE_DIR})
add_test(NAME Layout.IncludeRulesCatchEachViolation
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_rules_test.py ${PROJECT_SOURCE_DIR})

# docs/cli.md against every subcommand's --help, both ways (and the check catching a planted change).
add_test(NAME Docs.CliReferenceMatchesHelp
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs_test.py $<TARGET_FILE:crane> $<TARGET_FILE:crane-deploy>
                 ${PROJECT_SOURCE_DIR}/docs/cli.md)

# The plugins' contract with MuJoCo on tiny inline models.
crane_test(plugin_contract_test crane::plugins mujoco::mujoco)

# crane-deploy cross-built for arm64 (scripts/build_arm64.sh) under qemu against the x86 ecu-sim, sync mode:
# the native run's reduction (fails, naming them, without the cross build's packages).
add_test(NAME Deploy.Arm64UnderQemuMatchesNative
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/arm64_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:crane-deploy> ${PROJECT_SOURCE_DIR}/build-arm64)
set_tests_properties(Deploy.Arm64UnderQemuMatchesNative PROPERTIES TIMEOUT 120)

# The dynamic compensator's stability margin (studies/stability.h) and `crane stability`.
crane_test(stability_test crane::studies crane::sim crane::controller fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(stability_test PRIVATE CRANE_BIN="$<TARGET_FILE:crane>")
add_dependencies(stability_test crane)

# The Python package (pyproject.toml, python/; docs/python.md): `pip install .` of this checkout into a fresh venv,
# BUILD/python-venv, which the other Python tests use (the fixture python_package; its scikit-build folder
# BUILD/python-wheel is kept, so that a rerun compiles only what changed); then the package against the CLI, the
# example script, and MuJoCo's viewer under Xvfb.
set(CRANE_PYTHON_VENV "${CMAKE_BINARY_DIR}/python-venv")
add_test(NAME Python.PackageInstallsInAFreshVenv
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_package_test.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(Python.PackageInstallsInAFreshVenv PROPERTIES TIMEOUT 1800 FIXTURES_SETUP python_package
                     ENVIRONMENT "TMPDIR=${CRANE_TEST_TMPDIR}")
add_test(NAME Python.PackageRunsTheLabPathAsTheCliDoes
         COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1
                 ${CRANE_PYTHON_VENV}/bin/python ${CMAKE_CURRENT_SOURCE_DIR}/python_check.py ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:crane> ${CRANE_TEST_TMPDIR})
set_tests_properties(Python.PackageRunsTheLabPathAsTheCliDoes PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED python_package)
add_test(NAME Python.ExamplePlotsTheLabPath
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_example_test.sh ${PROJECT_SOURCE_DIR}
                 ${CRANE_PYTHON_VENV}/bin/python)
set_tests_properties(Python.ExamplePlotsTheLabPath PROPERTIES TIMEOUT 300 FIXTURES_REQUIRED python_package
                     ENVIRONMENT "TMPDIR=${CRANE_TEST_TMPDIR}")
add_test(NAME Python.ViewerShowsTheCrane
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_test.sh ${PROJECT_SOURCE_DIR} ${CRANE_PYTHON_VENV}/bin/python)
set_tests_properties(Python.ViewerShowsTheCrane PROPERTIES TIMEOUT 180 FIXTURES_REQUIRED python_package)

# The CMake package: this build installed into a temporary prefix, moved, and examples/consumer
# configured, built and run against it (cmake/Install.cmake).
add_test(NAME Package.ConsumerBuildsAgainstAMovedInstall
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(Package.ConsumerBuildsAgainstAMovedInstall PROPERTIES TIMEOUT 180 ENVIRONMENT "TMPDIR=${CRANE_TEST_TMPDIR}")

# The SocketCAN transport on a kernel CAN stack: a qemu virtual machine (TCG) with Debian's kernel, vcan0,
# crane-deploy against ecu-sim in sync mode (the same bytes as over UDP), ENOBUFS, EAGAIN and ENETDOWN
# (tests/vcan_vm_test.sh; fails, naming them, without qemu or the kernel files scripts/setup.sh provides).
add_executable(can_vm_probe can_vm_probe.cc)
target_include_directories(can_vm_probe PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_vm_probe PRIVATE crane::can crane::runtime fmt::fmt crane_warnings)
# `crane ecu-sim`'s own code without the workstation CLI's renderer libraries (tests/can_vm_ecu_main.cc).
add_executable(can_vm_ecu can_vm_ecu_main.cc ${PROJECT_SOURCE_DIR}/apps/ecu_cmd.cc)
target_include_directories(can_vm_ecu PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(can_vm_ecu PRIVATE crane_cli_base crane::ecu CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt
                      crane_warnings)
set_target_properties(can_vm_ecu PROPERTIES BUILD_RPATH "${MUJOCO_LIBRARY_DIR}")
add_test(NAME Deploy.SocketCanOnVcanInAVirtualMachine
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vcan_vm_test.sh $<TARGET_FILE:crane> ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE:crane-deploy> $<TARGET_FILE:can_vm_probe> ${PROJECT_SOURCE_DIR}/.deps/vm
                 $<TARGET_FILE:can_vm_ecu>)
set_tests_properties(Deploy.SocketCanOnVcanInAVirtualMachine PROPERTIES TIMEOUT 240 ENVIRONMENT "TMPDIR=${CRANE_TEST_TMPDIR}")
