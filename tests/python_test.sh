#!/usr/bin/env bash
# MuJoCo's interactive viewer with this project's plugins (scripts/view.sh: python -m crane_mujoco.view) under a
# virtual display, from the package tests/python_package_test.sh installed: it starts, and a screenshot of it is
# not blank. Waits for the window's pixels, bounded (no fixed sleeps).
# Usage: tests/python_test.sh SOURCE_DIR PYTHON [SCREENSHOT.png]
set -euo pipefail
root="$1"
python="$2"
shot="${3:-}"
source "$root/tests/lib.sh" python 1
[ -x "$python" ] || fail "$python missing: the test Python.PackageInstallsInAFreshVenv makes it"
"$python" -c "import crane_mujoco" || fail "crane_mujoco is not installed for $python"
export CRANE_PYTHON="$python"

# The viewer on its own X server (Xvfb picks a free display and writes its number to fd 3).
Xvfb -displayfd 3 -screen 0 1280x800x24 -nolisten tcp 3> "$t/display" 2> "$t/xvfb.log" &
pids+=($!)
for _ in $(seq 1 100); do [ -s "$t/display" ] && break; sleep 0.1; done
[ -s "$t/display" ] || fail "Xvfb did not start: $(cat "$t/xvfb.log")"
export DISPLAY=":$(head -1 "$t/display")"
# The server answers before the viewer starts (bounded): a viewer that cannot open the display is then
# the viewer's failure, and one whose server died says so with the server's log.
for _ in $(seq 1 100); do xwd -root -silent > /dev/null 2>&1 && break; sleep 0.1; done
xwd -root -silent > /dev/null 2>&1 || fail "Xvfb on $DISPLAY does not answer: $(tail -5 "$t/xvfb.log")"
LIBGL_ALWAYS_SOFTWARE=1 bash "$root/scripts/view.sh" --seconds 120 > "$t/view.log" 2>&1 &
pids+=($!)
# Screenshots until one shows the crane: its booms' orange (r > 150, g 60-170, b < 90) on more than
# 1000 pixels (the viewer's panels and floor have none), at most 90 s (the software renderer's first
# frames are slow on a loaded machine).
orange=0
for i in $(seq 1 90); do
  if ! kill -0 "${pids[-1]}" 2> /dev/null; then
    server=$(kill -0 "${pids[0]}" 2> /dev/null && echo running || echo gone)
    fail "the viewer exited: $(tail -5 "$t/view.log"); Xvfb on $DISPLAY, $server: $(tail -5 "$t/xvfb.log")"
  fi
  if xwd -root -silent > "$t/shot.xwd" 2> /dev/null &&
     ffmpeg -loglevel error -y -f xwd_pipe -i "$t/shot.xwd" -f rawvideo -pix_fmt rgb24 "$t/shot.rgb" 2> /dev/null; then
    orange=$("$python" -c "import sys, numpy as np; a = np.fromfile(sys.argv[1], np.uint8).reshape(-1, 3).astype(int); \
r, g, b = a[:, 0], a[:, 1], a[:, 2]; print(int(((r > 150) & (g > 60) & (g < 170) & (b < 90) & (r - b > 100)).sum()))" "$t/shot.rgb")
    [ "$orange" -gt 1000 ] && break
  fi
  sleep 1
done
[ "$orange" -gt 1000 ] || fail "the viewer never showed the crane ($orange orange pixels): $(tail -5 "$t/view.log")"
if [ -n "$shot" ]; then ffmpeg -loglevel error -y -f xwd_pipe -i "$t/shot.xwd" "$shot"; fi
ok "the viewer renders the crane under Xvfb ($orange orange pixels after ${i} s)"
echo "passed $passed"
