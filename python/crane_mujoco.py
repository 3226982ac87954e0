"""The crane in MuJoCo's own Python package: its plugins loaded, its model, its transducers.

    import crane_mujoco, mujoco
    model = crane_mujoco.load_model()          # mjcf/crane.xml with the hydraulic plugins
    data = mujoco.MjData(model)
    data.ctrl[crane_mujoco.VALVES["main"]] = 0.5  # the main valve half open, extending
    mujoco.mj_step(model, data)
    crane_mujoco.transducers(model, data)      # {"main": (x [m], p_a [Pa], p_b [Pa]), ...}

The version of the `mujoco` package must be the one the plugins were built against, pinned in
cmake/mujoco.version (scripts/setup.sh installs it into .deps/venv). The plugin library is
build/lib/libcrane_plugins.so, or $CRANE_PLUGIN_LIBRARY.
"""
import ctypes
import os
import pathlib

import mujoco

ROOT = pathlib.Path(__file__).resolve().parent.parent
PINNED = (ROOT / "cmake" / "mujoco.version").read_text().strip()
# Actuator index of each valve command in [-1, 1] (mjcf/crane.xml): the main and knuckle valves,
# and the telescope's one valve, read from its first stage's actuator (tele2-4 share the circuit
# and their controls are not read).
VALVES = {"main": 0, "knuckle": 1, "telescope": 2}
# The plugins' sensors: [position (sensor coordinates; x_t for the telescope) m, p_a Pa, p_b Pa].
TRANSDUCERS = {"main": "main_cylinder", "knuckle": "knuckle_cylinder", "telescope": "telescope_cylinders"}

_loaded = None


def plugin_library():
    """The plugin library's path: $CRANE_PLUGIN_LIBRARY, else the build tree's."""
    path = pathlib.Path(os.environ.get("CRANE_PLUGIN_LIBRARY", ROOT / "build" / "lib" / "libcrane_plugins.so"))
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no plugin library (bash scripts/build.sh builds it, "
                                "or set CRANE_PLUGIN_LIBRARY)")
    return path


def load_plugins(path=None):
    """Registers crane.cylinder and crane.telescope with the imported mujoco; once per process."""
    global _loaded
    if mujoco.__version__ != PINNED:
        raise RuntimeError(f"mujoco {mujoco.__version__} is imported, but the plugins are built against "
                           f"{PINNED} (cmake/mujoco.version): use .deps/venv/bin/python, or "
                           f"pip install mujoco=={PINNED}")
    path = pathlib.Path(path) if path else plugin_library()
    if _loaded is None:
        # After `import mujoco`: the plugin library's libmujoco.so.<version> is then the one already
        # loaded (the same soname), so the plugins register where MjModel looks for them.
        ctypes.CDLL(str(path), mode=ctypes.RTLD_GLOBAL)
        _loaded = path
    elif path.resolve() != _loaded.resolve():
        raise RuntimeError(f"{path}: plugins already loaded from {_loaded}")
    return _loaded


def load_model(xml=None):
    """mjcf/crane.xml (or `xml`) with the plugins loaded."""
    load_plugins()
    return mujoco.MjModel.from_xml_path(str(xml or ROOT / "mjcf" / "crane.xml"))


def transducers(model, data):
    """Each circuit's (position [m], p_a [Pa], p_b [Pa]) as the plugins' sensors read them."""
    out = {}
    for circuit, name in TRANSDUCERS.items():
        sensor = model.sensor(name)
        out[circuit] = tuple(float(v) for v in data.sensordata[sensor.adr[0]:sensor.adr[0] + sensor.dim[0]])
    return out


def tip(model, data):
    """The tip site's position in the world [m]."""
    return tuple(float(v) for v in data.site("tip").xpos)
