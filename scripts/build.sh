#!/usr/bin/env bash
# Sets up (scripts/setup.sh) and builds into build/; quick when up to date.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
if [ ! -f "$root/build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$root/build" -j"$(nproc)" >/dev/null
bash "$root/scripts/build_arm64.sh"  # crane-deploy for arm64 into build-arm64/ (its test is in build/'s ctest)
