#!/usr/bin/env bash
# The CMake package end to end (docs/install.md): `cmake --install` of this build into a temporary prefix,
# the prefix moved elsewhere (the package must not depend on where it was
# installed, nor on the source or build tree), its layout checked (programs in
# bin/, headers only under include/crane/ and include/mujoco/, the shipped
# files in share/crane/), no installed file naming the source tree, the build
# tree or the first prefix (grep over every file, binaries included), the
# installed `crane` and `crane-deploy` run with the source and build trees
# hidden (a tmpfs over each in a mount namespace of their own) and finding
# their model, weights and scenarios in the install; then examples/consumer
# configured against it with CMAKE_PREFIX_PATH, built, and its programs run:
# the controller alone (which must not link MuJoCo), the installed MJCF on
# MuJoCo with the installed plugin library, and crane::sim with the controller
# in lockstep.
# Usage: package_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"; src="$(cd "$2" && pwd)"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh" package 1
command -v unshare > /dev/null || fail "no unshare (util-linux): the installed programs' run with the source tree hidden needs it"

cmake --install "$build" --prefix "$t/staged" > "$t/install.log" || fail "cmake --install: $(tail -5 "$t/install.log")"
# Moved out of the build tree (TMPDIR is in it), so that hiding the trees below leaves the install.
moved="$(mktemp -d /tmp/crane-package-prefix.XXXXXX)"
trap 'cleanup; rm -rf "$moved"' EXIT
mv "$t/staged" "$moved/prefix"
p="$(realpath "$moved/prefix")"  # TMPDIR may carry a double slash; CMake prints the normalized path
case "$p/" in "$src/"* | "$build/"*) fail "the moved prefix $p is inside the source or build tree";; esac
for f in bin/crane bin/crane-deploy \
         lib/cmake/crane/craneConfig.cmake lib/cmake/crane/craneConfigVersion.cmake lib/cmake/crane/craneTargets.cmake \
         lib/libcrane_controller.a lib/libcrane_sim.a lib/libcrane_core.a lib/libcrane_plugins.so \
         include/crane/controller/deflection_controller.h include/crane/controller/io/crane_io.h \
         include/crane/core/errors.h include/crane/core/install_paths.h include/crane/sim/sim_crane.h \
         include/crane/backends/can/codec.h include/crane/scenario/scenario.h include/mujoco/mujoco.h \
         include/crane/runtime/deploy.h include/crane/runtime/replay.h include/crane/core/pacer.h \
         lib/libcrane_runtime.a \
         share/crane/mjcf/crane.xml share/crane/mjcf/crane_structure.xml share/crane/data/estimator_581kg.json \
         share/crane/scenarios/lab-path/compensated.yaml share/crane/sweeps/payload-and-gain.yaml \
         share/crane/sweeps/sets/imperfections.yaml share/bash-completion/completions/crane; do
  [ -e "$p/$f" ] || fail "the install has no $f"
done
ls "$p"/lib/libmujoco.so.* > /dev/null 2>&1 || fail "the install has no libmujoco.so.*"
[ "$(ls "$p/include" | tr '\n' ' ')" = "crane mujoco " ] || fail "include/ has more than crane/ and mujoco/: $(ls "$p/include")"
[ "$(ls "$p/include/crane/backends" | tr '\n' ' ')" = "can " ] ||
  fail "include/crane/backends/ holds more than the bus: $(ls "$p/include/crane/backends")"
[ "$(ls "$p/share/crane" | tr '\n' ' ')" = "data mjcf scenarios sweeps " ] || fail "share/crane/ holds: $(ls "$p/share/crane")"
ok "install tree: bin/crane and bin/crane-deploy, libraries, headers under include/crane/, plugin library, MuJoCo, share/crane/{mjcf,data,scenarios,sweeps}, CMake files"

# Every quoted include of an installed header names a file of the install (the project's as "crane/...").
bad=$(grep -rhoE '^#include "[^"]+"' "$p/include/crane" | sed 's/^#include "\(.*\)"/\1/' | sort -u |
      while read -r h; do [ -f "$p/include/$h" ] || echo "$h"; done)
[ -z "$bad" ] || fail "installed headers include what the install does not have under include/: $bad"
ok "the installed headers include each other as <crane/...> and need nothing else of the project"

# No installed file, binaries included, names the source tree, the build tree or the first prefix.
if named=$(grep -rlaF -e "$src" -e "$build" -e "$t/staged" "$p"); then
  for f in $named; do echo "$f: $(grep -aoF -e "$src" -e "$build" -e "$t/staged" "$f" | sort | uniq -c | head -3 | tr '\n' ' ')"; done
  fail "the installed files above name the source tree ($src), the build tree ($build) or the staging prefix"
fi
ok "no installed file names $src, $build or the staging prefix ($(find "$p" -type f | wc -l) files)"
readelf -d "$p/lib/libcrane_plugins.so" | grep -q 'R.*PATH.*\[\$ORIGIN\]' || fail "libcrane_plugins.so's RPATH is not \$ORIGIN"
readelf -d "$p/bin/crane" | grep -q 'R.*PATH.*\[\$ORIGIN/../lib\]' || fail "crane's RPATH is not \$ORIGIN/../lib: $(readelf -d "$p/bin/crane" | grep PATH)"
ok "libcrane_plugins.so finds MuJoCo beside itself, crane in ../lib"

# The installed programs with the source and build trees out of reach: a tmpfs over each, in a mount
# namespace of this command's own (as root; otherwise in a user namespace of its own too), from a
# working directory outside both.
userns=(); [ "$(id -u)" -eq 0 ] || userns=(--map-root-user)
hidden() {
  unshare "${userns[@]}" --mount --propagation private bash -c '
    src="$1"; build="$2"; shift 2
    mount -t tmpfs crane-hidden "$src" && { [ "${build#"$src"/}" != "$build" ] || mount -t tmpfs crane-hidden "$build"; } \
      || { echo "cannot hide $src and $build (mount -t tmpfs in a mount namespace)"; exit 97; }
    [ ! -e "$src/CMakeLists.txt" ] && [ ! -e "$build/CMakeCache.txt" ] || { echo "$src is still visible"; exit 98; }
    cd / && exec "$@"' hidden "$src" "$build" "$@"
}
out=$(hidden "$p/bin/crane" experiment lab-path --out "$moved/lab-path" --json 2>&1) || fail "the installed crane experiment lab-path, the trees hidden: $out"
grep -q '"reduction' <<< "$out" || fail "the installed crane experiment lab-path printed no reduction: $out"
[ -f "$moved/lab-path/lab-path_summary.json" ] || fail "the installed crane wrote no $moved/lab-path/lab-path_summary.json: $(ls "$moved/lab-path")"
out=$(hidden "$p/bin/crane" model-check --help 2>&1) || fail "crane model-check --help: $out"
grep -qF -- "$p/share/crane/mjcf/crane.xml" <<< "$out" || fail "crane model-check's default model is not the installed one: $out"
ok "the installed crane, source and build trees hidden: experiment lab-path from the install's model, weights and scenarios"
status=0
out=$(hidden "$p/bin/crane-deploy" deploy --can udp:$port:$((port + 1)) --scenario "$p/share/crane/scenarios/lab-path/no-such.yaml" 2>&1) || status=$?
[ "$status" -eq 2 ] && grep -qF "$p/share/crane/scenarios/lab-path/no-such.yaml" <<< "$out" || fail "crane-deploy with a missing scenario exited $status: $out"
# The default scenario and weights (no --scenario): loaded from the install, then no ECU answers (exit 1;
# a default it could not find would be bad input, exit 2, naming the path).
status=0
out=$(hidden "$p/bin/crane-deploy" deploy --can udp:$((port + 2)):$((port + 3)) --connect-timeout 0.1 2>&1) || status=$?
[ "$status" -eq 1 ] && grep -q "no crane ECU on udp:" <<< "$out" || fail "crane-deploy with the default scenario exited $status: $out"
ok "the installed crane-deploy, the trees hidden: the default scenario and weights load from the install"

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
