#!/usr/bin/env bash
# The crane in MuJoCo's interactive viewer, with the hydraulic plugins live and the valve commands on the viewer's
# control sliders: `python -m crane_mujoco.view` (python/crane_mujoco/view.py) of the installed package. Needs a
# display. The Python is $CRANE_PYTHON, else .deps/venv's (scripts/setup.sh), where the package is installed from
# this checkout (pip install .) when it is not there yet.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
python="${CRANE_PYTHON:-$root/.deps/venv/bin/python}"
if [ ! -x "$python" ]; then
  echo "view: $python is missing: bash scripts/setup.sh makes .deps/venv (or set CRANE_PYTHON)" >&2
  exit 2
fi
if ! "$python" -c "import crane_mujoco" 2> /dev/null; then
  echo "view: installing crane_mujoco into $("$python" -c 'import sys; print(sys.prefix)') (pip install $root)" >&2
  "$python" -m pip install --quiet --disable-pip-version-check "$root"
fi
exec "$python" -m crane_mujoco.view "$@"
