"""The flexible hydraulic loader crane in MuJoCo's own Python package (docs/python.md).

    import crane_mujoco, mujoco
    result = crane_mujoco.run("scenarios/lab-path/compensated.yaml")  # the runs, as `crane run` runs them
    result.summary["metrics"]["static_deflection_mm"], result.traces["compensated"]["tip_z_m"]

    model = crane_mujoco.load_model()            # mjcf/crane.xml with the hydraulic plugins
    data = mujoco.MjData(model)
    crane_mujoco.rest(model, data)               # at the lab path's start, the chambers at their static pressures
    mujoco.mj_step(model, data)
    crane_mujoco.transducers(model, data)        # {"main": (x [m], p_a [Pa], p_b [Pa]), ...}

Importing it imports mujoco first and registers the plugins with mujoco.mj_loadPluginLibrary: the plugin library
and the bindings link the libmujoco of that mujoco package, the version pinned when the package was built.
"""
import json
import os
import pathlib
from dataclasses import dataclass

import mujoco

HERE = pathlib.Path(__file__).resolve().parent
PINNED = (HERE / "mujoco.version").read_text().strip()  # cmake/mujoco.version when the package was built
PLUGIN_LIBRARY = HERE / "libcrane_plugins.so"
# Actuator index of each valve command in [-1, 1] (mjcf/crane.xml): the main and knuckle valves, and the
# telescope's one valve, read from its first stage's actuator (tele2-4 share the circuit).
VALVES = {"main": 0, "knuckle": 1, "telescope": 2}
# The plugins' sensors: [position (sensor coordinates; x_t for the telescope) m, p_a Pa, p_b Pa].
TRANSDUCERS = {"main": "main_cylinder", "knuckle": "knuckle_cylinder", "telescope": "telescope_cylinders"}
DEFAULT_SCENARIO = "scenarios/lab-path/compensated.yaml"


def check_mujoco(version):
    """Refuses a mujoco other than the one the plugins and the bindings were built against."""
    if version != PINNED:
        raise RuntimeError(f"mujoco {version} is imported, but crane_mujoco is built against {PINNED} "
                           f"(cmake/mujoco.version): pip install mujoco=={PINNED}")


check_mujoco(mujoco.__version__)
mujoco.mj_loadPluginLibrary(str(PLUGIN_LIBRARY))  # crane.cylinder, crane.telescope
from . import _core  # noqa: E402  (after the plugins: it links the library just loaded)
from ._core import Controller, InputError, IoError, Scenario  # noqa: E402,F401

_core.set_share_dir(str(HERE))
TRACE_COLUMNS = tuple(_core.trace_columns())  # the CSV's header, in its order
PALETTE = _core.palette()  # {"unloaded": "#21b040", "uncompensated": ..., "compensated": ...}: the video's, the PNGs'


def part(run):
    """A run of a summary's "runs" (its payload and compensators): "unloaded", "uncompensated" or "compensated"."""
    return _core.part_of(run["payload_kg"], run["static_compensation"], run["dynamic_compensation"])


def colour(run):
    """A run's colour in the one palette (renders/palette.h), for plots of one's own: PALETTE[part(run)]."""
    return PALETTE[part(run)]


def shipped(relative):
    """A shipped file's path: mjcf/crane.xml, data/..., scenarios/..., sweeps/... inside the package."""
    return HERE / relative


def _resolve(path):
    """A path as given when it exists, else the shipped file of that name (scenarios/lab-path/compensated.yaml)."""
    p = pathlib.Path(os.fspath(path))
    if p.exists() or p.is_absolute() or not shipped(p).exists():
        return str(p)
    return str(shipped(p))


def load_scenario(path=DEFAULT_SCENARIO):
    """A scenario file, read and validated (InputError naming the file, line and key)."""
    return path if isinstance(path, Scenario) else Scenario(_resolve(path))


def load_model(xml=None):
    """mjcf/crane.xml (or `xml`) as a mujoco.MjModel, the plugins registered."""
    return mujoco.MjModel.from_xml_path(str(xml or shipped("mjcf/crane.xml")))


def _addresses(model, data):
    if not isinstance(model, mujoco.MjModel) or not isinstance(data, mujoco.MjData):
        raise TypeError(f"a mujoco.MjModel and its mujoco.MjData, not {type(model).__name__}, {type(data).__name__}")
    return model._address, data._address


def rest(model, data, scenario=DEFAULT_SCENARIO):
    """The crane of `scenario` at rest at its path's start, the chambers at their static pressures and the valves
    closed, at time 0 (the C++ runs' sim::PreparePlant): the scenario's payload and model overrides are set on
    `model`. Returns the unloaded crane's static tip z at the path's end [m], what a deflection is measured from."""
    return _core.prepare_plant(*_addresses(model, data), load_scenario(scenario))


def transducers(model, data):
    """Each circuit's (position [m], p_a [Pa], p_b [Pa]) as the plugins' sensors read them."""
    out = {}
    for circuit, name in TRANSDUCERS.items():
        sensor = model.sensor(name)
        out[circuit] = tuple(float(v) for v in data.sensordata[sensor.adr[0]:sensor.adr[0] + sensor.dim[0]])
    return out


def tip(model, data):
    """The tip (the laser tracker's reflector) (x, z) in the world [m]."""
    return _core.tip(*_addresses(model, data))


@dataclass
class Result:
    """A scenario's runs: the summary `crane run --json` prints, and each run's traces at 100 Hz as NumPy arrays
    ({run name: {column: array}}): every column of the run's CSV under its name (TRACE_COLUMNS, the numbers the
    CSV prints before its rounding), and "omega_f_rad_s", the bandpass centre. The runs are named "unloaded",
    "uncompensated" (when the scenario has a compensator) and the scenario's own run by what it is, "compensated"
    (or "uncompensated" without a compensator)."""
    summary: dict
    traces: dict


def run(path, out=None, jobs=0):
    """Runs a scenario file with its reference runs, as `crane run FILE.yaml` does (the same numbers); with `out`,
    the CSVs and the summary are written into that folder too."""
    summary, traces = _core.run(_resolve(path), "" if out is None else os.fspath(out), jobs)
    return Result(json.loads(summary), traces)
