#!/usr/bin/env bash
# The CMake package end to end (README, "Use it from your own CMake project"):
# `cmake --install` of this build into a temporary prefix, the prefix moved
# elsewhere (the package must not depend on where it was installed, nor on
# the source or build tree), then examples/consumer configured against it with
# CMAKE_PREFIX_PATH, built, and its programs run: the controller alone (which
# must not link MuJoCo), the installed MJCF on MuJoCo with the installed plugin
# library, and crane::sim with the controller in lockstep.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"; src="$(cd "$2" && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" package 1

cmake --install "$build" --prefix "$t/staged" > "$t/install.log" || fail "cmake --install: $(tail -5 "$t/install.log")"
mv "$t/staged" "$t/prefix"
p="$(realpath "$t/prefix")"  # TMPDIR may carry a double slash; CMake prints the normalized path
for f in lib/cmake/crane/craneConfig.cmake lib/cmake/crane/craneConfigVersion.cmake lib/cmake/crane/craneTargets.cmake \
         lib/libcrane_controller.a lib/libcrane_sim.a lib/libcrane_plugins.so include/controller/deflection_controller.h \
         include/controller/io/crane_io.h include/core/errors.h include/sim/sim_crane.h include/backends/can/codec.h \
         include/mujoco/mujoco.h share/crane/mjcf/crane.xml share/crane/mjcf/crane_structure.xml \
         share/crane/data/estimator_581kg.json share/crane/scenarios/lab-path/compensated.yaml; do
  [ -e "$p/$f" ] || fail "the install has no $f"
done
ls "$p"/lib/libmujoco.so.* > /dev/null 2>&1 || fail "the install has no libmujoco.so.*"
ok "install tree: libraries, headers, plugin library, MuJoCo, MJCF, data, scenarios, CMake files"
if grep -rlF -e "$src" -e "$build" -e "$t/staged" "$p/lib/cmake"; then
  fail "the installed CMake files above name the source tree, the build tree or the staging prefix"
fi
ok "no path into the source tree, the build tree or the install's first place in the CMake files"
readelf -d "$p/lib/libcrane_plugins.so" | grep -q 'R.*PATH.*\[\$ORIGIN\]' || fail "libcrane_plugins.so's RPATH is not \$ORIGIN"
ok "libcrane_plugins.so finds MuJoCo beside itself"

cmake -S "$src/examples/consumer" -B "$t/consumer" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$p" \
  > "$t/configure.log" 2>&1 || fail "configuring the consumer: $(cat "$t/configure.log")"
grep -q "crane 0.1.0 from $p/lib/cmake/crane" "$t/configure.log" || fail "the consumer did not find the moved install: $(cat "$t/configure.log")"
cmake --build "$t/consumer" -j2 > "$t/build.log" 2>&1 || fail "building the consumer: $(cat "$t/build.log")"
ok "the consumer configures and builds against the install"

out="$("$t/consumer/controller_consumer")" || fail "controller_consumer: $out"
echo "$out"
[[ "$out" =~ ^controller_consumer:\ t\ =\ 3\.00\ s,\ u\ =\ \[ ]] || fail "controller_consumer's output: $out"
if readelf -d "$t/consumer/controller_consumer" | grep -q mujoco; then fail "controller_consumer links MuJoCo"; fi
ok "the controller alone, without MuJoCo"

out="$("$t/consumer/plugin_consumer")" || fail "plugin_consumer: $out"
echo "$out"
[[ "$out" == "plugin_consumer: MuJoCo "*", "*" plugin instances, after 0.10 s the main cylinder's p_a is "*" bar" ]] \
  || fail "plugin_consumer's output: $out"
ok "the installed MJCF with the installed plugin library"

out="$("$t/consumer/sim_consumer")" || fail "sim_consumer: $out"
echo "$out"
[[ "$out" == "sim_consumer: after 2.0 s in lockstep the tip is at x = "* ]] || fail "sim_consumer's output: $out"
ok "crane::sim and the controller in lockstep"
echo "$passed checks passed"
