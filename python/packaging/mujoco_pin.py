"""scikit-build-core's metadata provider for the MuJoCo pin (pyproject.toml): cmake/mujoco.version is the one
place the version is written; the wheel's build requirement and its run-time dependency are both mujoco==<it>, so
the package links, and later loads, the libmujoco of the mujoco package the user imports."""
import pathlib
import re
import sys

# The bytecode Python cached for this module is beside it in the checkout by now: a build leaves nothing there.
_cached = pathlib.Path(__file__).parent / "__pycache__"
for _pyc in _cached.glob(f"{pathlib.Path(__file__).stem}.*.pyc"):
    _pyc.unlink(missing_ok=True)
if _cached.is_dir() and not any(_cached.iterdir()):
    _cached.rmdir()
sys.dont_write_bytecode = True

_VERSION_FILE = pathlib.Path("cmake") / "mujoco.version"  # the backend runs in the project's folder


def pinned():
    """mujoco==X.Y.Z from cmake/mujoco.version; a clear error for anything else in it."""
    text = _VERSION_FILE.read_text(encoding="utf-8").strip()
    if not re.fullmatch(r"[0-9]+\.[0-9]+\.[0-9]+", text):
        raise RuntimeError(f"{_VERSION_FILE}: '{text}' is not a MuJoCo version X.Y.Z")
    return f"mujoco=={text}"


def dynamic_metadata(field, settings):
    if field != "dependencies":
        raise RuntimeError(f"mujoco_pin provides 'dependencies', not '{field}'")
    also = settings.get("also", [])
    if set(settings) - {"also"} or not all(isinstance(r, str) for r in also):
        raise RuntimeError(f"mujoco_pin: settings {dict(settings)}: only 'also', a list of requirements")
    return [pinned(), *also]


def get_requires_for_dynamic_metadata(_settings):
    # Built against the same mujoco: its headers and libmujoco.so.X.Y.Z (cmake/MuJoCo.cmake finds them there).
    return [pinned()]
