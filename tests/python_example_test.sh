#!/usr/bin/env bash
# examples/python/lab_path.py with the installed package: it runs the lab path and writes its plot, a PNG of the
# size asked with the runs' colours on it (not a blank canvas); a bad scenario is exit code 2 with the message.
# Usage: tests/python_example_test.sh SOURCE_DIR PYTHON
set -euo pipefail
root="$1"
python="$2"
source "$root/tests/lib.sh" python-example 1
[ -x "$python" ] || fail "$python missing: the test Python.PackageInstallsInAFreshVenv makes it"
cd "$t"  # the shipped scenario, found inside the package: nothing of the checkout is read
PYTHONDONTWRITEBYTECODE=1 "$python" "$root/examples/python/lab_path.py" --out "$t/lab.png" > "$t/out.log" 2>&1 ||
  fail "lab_path.py: $(tail -5 "$t/out.log")"
grep -q "reduction 99\.[0-9]*%" "$t/out.log" || fail "lab_path.py printed no 99% reduction: $(cat "$t/out.log")"
"$python" - "$t/lab.png" <<'PY' || fail "the plot is not the lab path's in the one palette"
import sys
import matplotlib.image as img
import crane_mujoco
a = img.imread(sys.argv[1])
assert a.shape[:2] == (450, 800), a.shape
rgb = a[..., :3]
def pixels(hex_colour):
    c = tuple(int(hex_colour[i:i + 2], 16) / 255 for i in (1, 3, 5))
    return int((abs(rgb - c).max(axis=-1) < 0.05).sum())
# The uncompensated and compensated runs in the palette's colours (the video's, the CLI's PNGs'), each on more
# than 300 pixels; matplotlib's own first two colours nowhere.
assert crane_mujoco.PALETTE == {"unloaded": "#21b040", "uncompensated": "#00a8c7", "compensated": "#d121d1"}, \
    crane_mujoco.PALETTE
for part in ("uncompensated", "compensated"):
    n = pixels(crane_mujoco.PALETTE[part])
    assert n > 300, (part, n)
for name, c in (("C0 blue", "#1f77b4"), ("C1 orange", "#ff7f0e")):
    assert pixels(c) < 20, (name, pixels(c))
PY
ok "lab_path.py: $(cat "$t/out.log")"
printf 'name: x\npayload: [1\n' > "$t/bad.yaml"
status=0
PYTHONDONTWRITEBYTECODE=1 "$python" "$root/examples/python/lab_path.py" --scenario "$t/bad.yaml" --out "$t/bad.png" \
  > "$t/bad.log" 2>&1 || status=$?
[ "$status" = 2 ] || fail "a bad scenario: exit $status, not 2: $(cat "$t/bad.log")"
grep -q "/bad\.yaml:3: " "$t/bad.log" || fail "the message does not name the file and line: $(cat "$t/bad.log")"
[ ! -e "$t/bad.png" ] || fail "a bad scenario left a PNG"
ok "a bad scenario: exit 2, $(cat "$t/bad.log")"
echo "passed $passed"
