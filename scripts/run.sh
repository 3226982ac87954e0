#!/usr/bin/env bash
# The main job: sets up, builds, and runs `crane` with the given arguments
# (default: the model check, until the lab-path experiment lands).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/build.sh"
if [ $# -eq 0 ]; then set -- model-check; fi
exec "$root/build/bin/crane" "$@"
