#!/usr/bin/env bash
# `pip install .` of the checkout into a fresh virtual environment (the ctest fixture python_package; the other
# Python tests use the environment it leaves in BUILD/python-venv): pip's build isolation fetches scikit-build-core,
# nanobind and the pinned mujoco from PyPI, CMake builds the plugin library and the bindings only
# (CRANE_PYTHON_PACKAGE) in BUILD/python-wheel/, kept, so that a rerun rebuilds only what changed.
# Checks: the package's dependency is the pin of cmake/mujoco.version; the bindings link libcrane_plugins.so and
# carry no copy of the plugins; the checkout is left without __pycache__. Prints the install's time, the wheel's size.
# Usage: tests/python_package_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
root="$1"
build="$2"
source "$root/tests/lib.sh" python-package 1
venv="$build/python-venv"
pin="$(tr -d ' \n' < "$root/cmake/mujoco.version")"

rm -rf "$venv"
python3 -m venv "$venv" || fail "python3 -m venv $venv"
start=$(date +%s%N)
if ! "$venv/bin/pip" install --disable-pip-version-check -v "$root[examples]" > "$t/pip.log" 2>&1; then
  tail -40 "$t/pip.log"
  fail "pip install $root[examples] (the log's end above)"
fi
ms=$(( ($(date +%s%N) - start) / 1000000 ))
size=$(sed -n 's/.*Created wheel for crane-mujoco: .*size=\([0-9]*\).*/\1/p' "$t/pip.log")
[ -n "$size" ] || fail "pip's log names no crane-mujoco wheel: $(grep -i wheel "$t/pip.log" | tail -3)"
compiled=$(grep -c "Building CXX object" "$t/pip.log" || true)
ok "pip install . in a fresh venv: $((ms / 1000)).$(( ms % 1000 / 100 )) s ($compiled files compiled)," \
   "the wheel $((size / 1024)) KiB"

py="$venv/bin/python"
requires=$("$py" -c "import importlib.metadata as m; print(' '.join(m.requires('crane-mujoco')))")
case " $requires " in
  *" mujoco==$pin "*) ok "the package requires mujoco==$pin (cmake/mujoco.version): $requires" ;;
  *) fail "the package requires '$requires', not mujoco==$pin (cmake/mujoco.version)" ;;
esac
"$py" -c "import mujoco; assert mujoco.__version__ == '$pin', mujoco.__version__" || fail "mujoco $pin is not installed"
ok "mujoco $pin installed beside it"

package=$("$py" -c "import importlib.util as u; print(u.find_spec('crane_mujoco').submodule_search_locations[0])")
[ "$package" = "$venv/lib/python3.$("$py" -c 'import sys; print(sys.version_info[1])')/site-packages/crane_mujoco" ] ||
  fail "crane_mujoco is imported from $package, not the venv's site-packages"
core=$(ls "$package"/_core.*.so)
readelf -d "$core" | grep -q 'NEEDED.*\[libcrane_plugins.so\]' || fail "$core does not link libcrane_plugins.so"
readelf -d "$core" | grep -q "RUNPATH.*\$ORIGIN/../mujoco" || fail "$core has no RUNPATH to the mujoco package"
# One copy of the plugins in the process: the bindings use the library's registration, they do not define one.
if nm -D --defined-only "$core" | c++filt | grep -q 'crane::plugins::RegisterHydraulicPlugins'; then
  fail "$core has its own copy of the plugins (RegisterHydraulicPlugins defined)"
fi
ok "the bindings link libcrane_plugins.so and libmujoco.so.$pin through the mujoco package, no copy of the plugins"
for d in mjcf/crane.xml data/estimator_581kg.json scenarios/lab-path/compensated.yaml sweeps mujoco.version; do
  [ -e "$package/$d" ] || fail "the package has no $d"
done
ok "the package ships mjcf/, data/, scenarios/, sweeps/ and the pin"

# The build's hook (python/packaging/) and the package write no bytecode into the checkout.
caches=$(find "$root/python" "$root/examples" -name __pycache__ | head -3)
[ -z "$caches" ] || fail "__pycache__ written into the checkout: $caches"
ok "no __pycache__ in the checkout's python/ and examples/"
echo "passed $passed"
