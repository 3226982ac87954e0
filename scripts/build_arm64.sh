#!/usr/bin/env bash
# Cross-builds crane-deploy for arm64 into build-arm64/ (CRANE_RUNTIME_ONLY,
# cmake/toolchains/aarch64-linux-gnu.cmake) and stages its install in
# build-arm64/stage (docs/can.md, "Building for a target"); quick when up to
# date. Needs what scripts/setup.sh installs; without it, fails naming what is
# missing (a missing cross build is a failure, not a skipped test).
# Usage: build_arm64.sh [extra cmake configure arguments, e.g. -DCMAKE_INSTALL_PREFIX=/opt/crane]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tree="$root/build-arm64"
missing=()
command -v aarch64-linux-gnu-g++ > /dev/null || missing+=(g++-aarch64-linux-gnu)
dpkg-query -W -f='${Status}' libfmt-dev:arm64 2> /dev/null | grep -q "install ok installed" || missing+=(libfmt-dev:arm64)
[ -f "$root/.deps/aarch64-linux-gnu/.complete" ] || missing+=(libyaml-cpp-dev:arm64)
if [ ${#missing[@]} -gt 0 ]; then
  echo "build_arm64: cannot build, missing ${missing[*]} (scripts/setup.sh installs them)" >&2
  exit 1
fi
if [ ! -f "$tree/CMakeCache.txt" ] || [ $# -gt 0 ]; then
  cmake -S "$root" -B "$tree" -DCMAKE_BUILD_TYPE=Release -DCRANE_RUNTIME_ONLY=ON \
    -DCMAKE_TOOLCHAIN_FILE="$root/cmake/toolchains/aarch64-linux-gnu.cmake" "$@" > /dev/null
fi
cmake --build "$tree" -j"$(nproc)" > /dev/null
rm -rf "$tree/stage"
DESTDIR="$tree/stage" cmake --install "$tree" > /dev/null
