#!/usr/bin/env bash
# The crane in MuJoCo's interactive viewer, with the hydraulic plugins live and the valve commands
# on the viewer's control sliders (python/view.py). Needs a display; `bash scripts/build.sh` first.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
python="$root/.deps/venv/bin/python"
if [ ! -x "$python" ]; then
  echo "view: $python is missing: bash scripts/setup.sh installs the pinned mujoco package" >&2
  exit 2
fi
PYTHONPATH="$root/python${PYTHONPATH:+:$PYTHONPATH}" exec "$python" "$root/python/view.py" "$@"
