# libFuzzer targets, one per parser of outside input (issue 11, part 12):
#
#   can_decoder_fuzz   CAN frames into backends/can Decoder (decoder_fuzz.cc)
#   candump_fuzz       candump log lines, can::ParseCandumpLine (crane replay)
#   scenario_fuzz      scenario YAML, scenario::ParseScenario after YAML::Load
#   sweep_fuzz         sweep YAML, studies::ParseSweep (base scenarios from sweeps/)
#   estimator_fuzz     estimator weights JSON, DeflectionEstimator::FromJson
#   attributes_fuzz    MJCF plugin attribute text, plugins::attribute::*
#
# Each is built by clang with -fsanitize=fuzzer,address,undefined
# -fno-sanitize-recover=undefined: the parser's own sources are compiled
# (instrumented) into the target, everything else (the project's other
# libraries as g++ built them, MuJoCo, yaml-cpp, fmt) is linked as it is.
# A bad input must be rejected with the parser's own error type; a crash,
# a sanitizer report, a leak, another exception or a broken invariant
# (each target says which) is a finding.
#
# The seed corpus is fuzz/corpus/<target>/. ctest runs each target briefly
# (Fuzz.*ShortRun, fixed seed, the committed corpus read only, new inputs
# into a temporary folder); scripts/fuzz.sh [RUNS] is the long run.
# Without clang (or its libFuzzer runtime) the tests are still registered and
# each fails naming what is missing: a missing tool is a failure, not a
# target that silently disappears (issue 19, part 7).

find_program(CRANE_CLANGXX clang++)
find_program(CRANE_CLANG clang)
set(CRANE_FUZZ_MISSING "")
if(NOT CRANE_CLANGXX OR NOT CRANE_CLANG OR NOT EXISTS "${CRANE_CLANGXX}" OR NOT EXISTS "${CRANE_CLANG}")
  set(CRANE_FUZZ_MISSING "clang or clang++ not found (CRANE_CLANG=${CRANE_CLANG}, CRANE_CLANGXX=${CRANE_CLANGXX}); package clang")
else()
  # The libFuzzer runtime is a separate Debian package (libclang-rt-14-dev).
  set(_probe "${CMAKE_CURRENT_BINARY_DIR}/probe")
  file(WRITE "${_probe}.cc" "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(COMMAND ${CRANE_CLANGXX} -fsanitize=fuzzer,address,undefined "${_probe}.cc" -o "${_probe}"
                  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _probe_rc EQUAL 0)
    set(CRANE_FUZZ_MISSING "${CRANE_CLANGXX} cannot link -fsanitize=fuzzer; package libclang-rt-14-dev")
  endif()
endif()
if(CRANE_FUZZ_MISSING)
  message(WARNING "fuzz: ${CRANE_FUZZ_MISSING}. The Fuzz tests will fail; scripts/setup.sh installs clang and "
                  "libclang-rt-14-dev (or configure with -DCRANE_BUILD_FUZZ=OFF to leave them out)")
else()
  message(STATUS "fuzz: libFuzzer targets with ${CRANE_CLANGXX}")
endif()

set(CRANE_FUZZ_FLAGS -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
set(CRANE_FUZZ_CORPUS "${CMAKE_CURRENT_SOURCE_DIR}/corpus")
set(CRANE_CAN_GENERATED "${CMAKE_BINARY_DIR}/backends/can/generated")
# The project's headers: a change to any rebuilds the targets (add_custom_command has no header scanning).
file(GLOB_RECURSE CRANE_FUZZ_HEADERS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/backends/*.h" "${PROJECT_SOURCE_DIR}/controller/*.h"
     "${PROJECT_SOURCE_DIR}/sim/*.h" "${PROJECT_SOURCE_DIR}/plugins/*.h" "${PROJECT_SOURCE_DIR}/hydraulics/*.h"
     "${PROJECT_SOURCE_DIR}/scenario/*.h" "${PROJECT_SOURCE_DIR}/core/*.h")

# crane_fuzz(NAME SOURCES a.cc... [C_SOURCES b.c...] [LIBS target|-lflag...]
#            [DEFINES X=Y...] [FLAGS flag...] [DEPENDS target...] RUNS n
#            [MAX_LEN n] [TEST name])
# SOURCES/C_SOURCES are instrumented; LIBS (CMake targets or linker flags) are
# linked in a group as they are. The short test (TEST, default
# Fuzz.<NAME>ShortRun) runs RUNS inputs of at most MAX_LEN bytes.
function(crane_fuzz name)
  cmake_parse_arguments(F "" "RUNS;MAX_LEN;TEST" "SOURCES;C_SOURCES;LIBS;DEFINES;DEPENDS;FLAGS" ${ARGN})
  if(NOT F_TEST)
    set(F_TEST "Fuzz.${name}ShortRun")
  endif()
  if(CRANE_FUZZ_MISSING)  # the test that says why there is no target
    add_test(NAME ${F_TEST} COMMAND sh -c "echo \"FAIL: no fuzz target ${name}: $0\"; exit 1" "${CRANE_FUZZ_MISSING}")
    return()
  endif()
  set(out "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/${name}")
  set(includes -I${PROJECT_SOURCE_DIR} -I${MUJOCO_INCLUDE_DIR} -I${EIGEN3_INCLUDE_DIR} -I${CRANE_CAN_GENERATED})
  set(defines)
  foreach(d IN LISTS F_DEFINES)
    list(APPEND defines "-D${d}")
  endforeach()
  set(commands)
  set(objects)
  foreach(c IN LISTS F_C_SOURCES)
    get_filename_component(stem "${c}" NAME_WE)
    set(o "${CMAKE_CURRENT_BINARY_DIR}/${name}_${stem}.o")
    list(APPEND commands COMMAND ${CRANE_CLANG} ${CRANE_FUZZ_FLAGS} -fsanitize=fuzzer-no-link -w ${includes} -c "${c}" -o "${o}")
    list(APPEND objects "${o}")
  endforeach()
  set(libs)
  set(lib_targets)
  foreach(l IN LISTS F_LIBS)
    if(TARGET ${l})
      list(APPEND libs "$<TARGET_FILE:${l}>")
      get_target_property(imported ${l} IMPORTED)
      if(NOT imported)
        list(APPEND lib_targets ${l})
      endif()
    else()
      list(APPEND libs "${l}")
    endif()
  endforeach()
  add_custom_command(
    OUTPUT "${out}"
    ${commands}
    COMMAND ${CRANE_CLANGXX} -std=c++20 ${CRANE_FUZZ_FLAGS} ${F_FLAGS} ${includes} ${defines} ${F_SOURCES} ${objects}
            -Wl,--start-group ${libs} -Wl,--end-group -Wl,-rpath,${MUJOCO_LIBRARY_DIR} -o "${out}"
    DEPENDS ${F_SOURCES} ${F_C_SOURCES} ${F_DEPENDS} ${lib_targets} ${CRANE_FUZZ_HEADERS}
    COMMENT "clang: fuzz target ${name} (libFuzzer, ASan, UBSan)"
    VERBATIM)
  add_custom_target(${name} ALL DEPENDS "${out}")
  foreach(d IN LISTS F_DEPENDS)
    if(TARGET ${d})
      add_dependencies(${name} ${d})
    endif()
  endforeach()
  foreach(l IN LISTS lib_targets)
    add_dependencies(${name} ${l})
  endforeach()
  if(NOT F_MAX_LEN)
    set(F_MAX_LEN 4096)
  endif()
  add_test(NAME ${F_TEST}
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/short_run.sh" "${out}" "${CRANE_FUZZ_CORPUS}/${name}"
                   -runs=${F_RUNS} -seed=1 -max_len=${F_MAX_LEN})
  set_tests_properties(${F_TEST} PROPERTIES TIMEOUT 120)
endfunction()

set(src "${PROJECT_SOURCE_DIR}")
set(can_c "${CRANE_CAN_GENERATED}/crane_can.c")
set(sim_libs crane_studies crane_sim crane_scenario crane_metrics crane_plugins_static crane_controller crane_interface crane_hydraulics crane_kinematics crane_core mujoco::mujoco
             -lyaml-cpp -lfmt -lpthread)

# candump_fuzz's first finding, a stack use after scope in the old
# ParseCandumpLine (strtoul's end pointer into a destroyed temporary), is gone
# with the strict parser that checks every character before converting.
crane_fuzz(can_decoder_fuzz TEST CanCodec.DecoderFuzzShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/decoder_fuzz.cc ${src}/backends/can/codec.cc ${src}/backends/can/candump.cc
           C_SOURCES ${can_c} LIBS -lfmt DEPENDS crane_can RUNS 200000 MAX_LEN 256)
crane_fuzz(candump_fuzz TEST Fuzz.CandumpLineShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/candump_fuzz.cc ${src}/backends/can/codec.cc ${src}/backends/can/candump.cc
           C_SOURCES ${can_c} LIBS -lfmt DEPENDS crane_can RUNS 200000 MAX_LEN 128)
crane_fuzz(scenario_fuzz TEST Fuzz.ScenarioShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scenario_fuzz.cc ${src}/scenario/scenario.cc
           LIBS ${sim_libs} RUNS 20000 MAX_LEN 2048)
crane_fuzz(sweep_fuzz TEST Fuzz.SweepShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/sweep_fuzz.cc ${src}/studies/batch.cc ${src}/scenario/scenario.cc
           DEFINES CRANE_FUZZ_SWEEP_DIR="${src}/sweeps"
           LIBS ${sim_libs} RUNS 10000 MAX_LEN 1024)
crane_fuzz(estimator_fuzz TEST Fuzz.EstimatorWeightsShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/estimator_fuzz.cc ${src}/controller/estimator/estimator.cc
           LIBS crane_controller crane_interface crane_kinematics -lfmt RUNS 20000 MAX_LEN 8192)
crane_fuzz(attributes_fuzz TEST Fuzz.PluginAttributesShortRun
           SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/attributes_fuzz.cc ${src}/plugins/attributes.cc
           LIBS mujoco::mujoco -lfmt RUNS 200000 MAX_LEN 128)
