"""The installed crane_mujoco package (tests/python_package_test.sh installs it into a fresh venv): one libmujoco
in the process; the model loads, rests with its chambers at the static pressures, steps, and its valves drive the
cylinders; the lab path's runs give `crane run`'s numbers to the last digit and its CSV's trace; the controller
in a Python loop of mujoco steps gives the C++ lockstep run's trace bit for bit; bad input raises the project's
message. Usage: python_check.py SOURCE_DIR CRANE_BIN WORK_DIR"""
import csv
import json
import math
import pathlib
import shutil
import subprocess
import sys
import tempfile

import mujoco

import crane_mujoco

CIRCUITS = ("main", "knuckle", "telescope")
# What differs between two runs of the same numbers: the wall time, and the files one of them wrote.
NOT_COMPARED = {"wall_s", "realtime_factor"}
CLI_ONLY = {"csv", "summary_file", "plots"}


def check_one_libmujoco():
    maps = pathlib.Path("/proc/self/maps").read_text().splitlines()
    libs = {line.split()[-1] for line in maps if "libmujoco.so" in line}
    plugins = {line.split()[-1] for line in maps if "libcrane_plugins.so" in line}
    mujoco_dir = pathlib.Path(mujoco.__file__).resolve().parent
    assert len(libs) == 1 and pathlib.Path(next(iter(libs))).parent == mujoco_dir, libs
    assert plugins == {str(crane_mujoco.PLUGIN_LIBRARY)}, plugins
    print(f"one libmujoco in the process: {next(iter(libs))}; the plugins from {next(iter(plugins))}")


def check_rest_and_valves():
    model = crane_mujoco.load_model()
    assert model.nu == 6 and model.na == 12, (model.nu, model.na)
    data = mujoco.MjData(model)
    unloaded_z = crane_mujoco.rest(model, data)
    mujoco.mj_step(model, data)
    t = crane_mujoco.transducers(model, data)
    print("one step from rest [m, bar, bar]:",
          {k: (round(v[0], 5), round(v[1] / 1e5, 1), round(v[2] / 1e5, 1)) for k, v in t.items()})
    # The booms hang on the oil: the main and knuckle a-chambers carry them, 50-250 bar, from the first step.
    for circuit in ("main", "knuckle"):
        bar = t[circuit][1] / 1e5
        assert 50 < bar < 250, f"{circuit} p_a {bar:.1f} bar"
    sc = crane_mujoco.load_scenario()
    assert abs(t["main"][0] - sc.path_from[0]) < 1e-4, (t["main"][0], sc.path_from)
    assert 3.0 < unloaded_z < 3.5, unloaded_z
    # Closed, the crane stays; the main valve opened both ways, the cylinder follows.
    x0 = t["main"][0]
    for _ in range(1000):
        mujoco.mj_step(model, data)
    still = crane_mujoco.transducers(model, data)["main"][0] - x0
    data.ctrl[crane_mujoco.VALVES["main"]] = 0.6
    for _ in range(1000):
        mujoco.mj_step(model, data)
    out = crane_mujoco.transducers(model, data)["main"][0] - x0
    data.ctrl[crane_mujoco.VALVES["main"]] = -0.6
    for _ in range(2000):
        mujoco.mj_step(model, data)
    back = crane_mujoco.transducers(model, data)["main"][0] - x0
    print(f"main cylinder from rest: closed 1 s {still * 1e3:+.3f} mm, then 1 s at +0.6 {out * 1e3:+.2f} mm, "
          f"then 2 s at -0.6 {back * 1e3:+.2f} mm")
    assert abs(still) < 0.1e-3, still
    assert out > 5e-3, out
    assert back < out - 10e-3, (out, back)


def flatten(value, prefix=""):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(flatten(v, f"{prefix}{k}."))
        return out
    if isinstance(value, list):
        out = {}
        for i, v in enumerate(value):
            out.update(flatten(v, f"{prefix}{i}."))
        return out
    return {prefix[:-1]: value}


def check_run_against_cli(root, crane, work):
    scenario = str(root / "scenarios/lab-path/compensated.yaml")
    out = work / "cli"
    cli = subprocess.run([crane, "run", scenario, "--out", str(out), "--json"], capture_output=True, text=True)
    assert cli.returncode == 0, (cli.returncode, cli.stderr[-2000:])
    ours = crane_mujoco.run(scenario)
    theirs, mine = flatten(json.loads(cli.stdout)), flatten(ours.summary)
    leaf = lambda key: key.split(".")[-1]  # noqa: E731
    only_cli = {k for k in theirs if CLI_ONLY & set(k.split("."))}
    assert set(theirs) - only_cli == set(mine), sorted(set(theirs) ^ set(mine))
    compared = 0
    for key, v in mine.items():
        if leaf(key) in NOT_COMPARED:
            continue
        if key in ("model", "weights"):  # the shipped file: the package's copy and the build tree's
            assert pathlib.Path(v).read_bytes() == pathlib.Path(theirs[key]).read_bytes(), (key, v, theirs[key])
            continue
        assert v == theirs[key] and type(v) is type(theirs[key]), (key, v, theirs[key])
        compared += isinstance(v, (int, float)) and not isinstance(v, bool)
    # The package's shipped files (core::SetShareDir), not the build tree's or the program's (python's) share/.
    assert pathlib.Path(ours.summary["model"]).is_relative_to(crane_mujoco.HERE), ours.summary["model"]
    assert pathlib.Path(ours.summary["weights"]).is_relative_to(crane_mujoco.HERE), ours.summary["weights"]
    m = ours.summary["metrics"]
    print(f"crane_mujoco.run and crane run: {compared} numbers of the summary the same, to the last digit "
          f"(static deflection {m['static_deflection_mm']!r} mm, reduction {m['reduction_pct']!r}%, "
          f"motion max |dz| {m['motion_max_z_mm']!r} mm)")
    assert compared > 20, compared
    # Each run's trace against the CLI's CSV: every column, under the CSV's name and in its order, each number
    # printed at the CSV's precision the CSV's text (studies/lockstep.cc: %.2f for the time, %.6g for the
    # payload estimate, else %.9g). The runs are named for what they are, the CSV files too.
    assert list(ours.traces) == ["unloaded", "uncompensated", "compensated"], list(ours.traces)
    assert [r["name"] for r in ours.summary["runs"]] == list(ours.traces), ours.summary["runs"]
    numbers = 0
    for name, trace in ours.traces.items():
        with open(out / f"compensated_{name}.csv", newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            rows = list(reader)
        assert list(crane_mujoco.TRACE_COLUMNS) == header, (crane_mujoco.TRACE_COLUMNS, header)
        assert list(trace) == header + ["omega_f_rad_s"], (name, list(trace))
        for i, column in enumerate(header):
            values = trace[column]
            assert values.dtype.name == "float64" and values.shape == (len(rows),), (name, column, values.shape)
            six = column in ("payload_estimate_kg", "edge_scale")
            fmt = ".2f" if column == "time_s" else ".6g" if six else ".9g"
            text = [format(v, fmt) for v in values]
            bad = [k for k, (a, row) in enumerate(zip(text, rows)) if a != row[i]]
            assert not bad, (name, column, bad[:3], text[bad[0]], rows[bad[0]][i])
            numbers += len(values)
    print(f"the traces of {', '.join(ours.traces)}: all {len(header)} columns of the CSVs, each number the "
          f"CSV's to the digit ({numbers} numbers, {len(rows)} rows per run)")
    return ours


def check_controller_loop(ours):
    """The bound controller on the mujoco model, stepped from Python as the lockstep run steps it (sim_crane.cc:
    mj_step1, the controller between, mj_step2), reproduces the C++ run's tip trace exactly."""
    sc = crane_mujoco.load_scenario()
    model = crane_mujoco.load_model()
    data = mujoco.MjData(model)
    unloaded_z = crane_mujoco.rest(model, data, sc)
    ctrl = crane_mujoco.Controller(sc)
    h, ts = model.opt.timestep, ctrl.period
    mujoco.mj_step1(model, data)
    tip_z = []
    for k in range(round(sc.duration_s / ts) + 1):
        while data.time < k * ts - 0.5 * h:
            mujoco.mj_step2(model, data)
            mujoco.mj_step1(model, data)
        t = crane_mujoco.transducers(model, data)
        position = [t[c][0] for c in CIRCUITS]
        if k == 0:
            ctrl.start(position)
        u = ctrl.step(data.time, position, [t[c][1] for c in CIRCUITS], [t[c][2] for c in CIRCUITS])["u"]
        data.ctrl[0], data.ctrl[1], data.ctrl[2:6] = u[0], u[1], u[2]  # tele1-4 on the one telescope valve
        tip_z.append(crane_mujoco.tip(model, data)[1])
    cpp = ours.traces["compensated"]["tip_z_m"]
    assert len(tip_z) == len(cpp) and all(a == b for a, b in zip(tip_z, cpp)), "the Python loop's tip differs"
    print(f"the controller in a Python loop: {len(tip_z)} steps, the tip the lockstep run's bit for bit, "
          f"{(tip_z[-1] - unloaded_z) * 1e3:+.3f} mm from the unloaded crane at the end")


def expect_input_error(call, *parts):
    try:
        call()
    except crane_mujoco.InputError as e:
        assert isinstance(e, ValueError)
        for p in parts:
            assert p in str(e), (p, str(e))
        return str(e)
    raise AssertionError(f"no InputError ({parts})")


def check_bad_input(work):
    bad = work / "bad.yaml"
    text = (crane_mujoco.shipped("scenarios/lab-path/compensated.yaml").read_text()
            .replace("payload: 581", "payload: -5"))
    bad.write_text(text)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if s.startswith("payload:"))
    msg = expect_input_error(lambda: crane_mujoco.run(bad), f"{bad}:{line}: payload")
    expect_input_error(lambda: crane_mujoco.load_scenario(bad), f"{bad}:{line}: payload")
    expect_input_error(lambda: crane_mujoco.run(work / "missing.yaml"), str(work / "missing.yaml"))
    print(f"bad input raises crane_mujoco.InputError: {msg}")
    try:
        crane_mujoco.check_mujoco("0.0.0")
        raise AssertionError("a wrong mujoco version was accepted")
    except RuntimeError as e:
        assert crane_mujoco.PINNED in str(e), e


def main():
    root, crane = pathlib.Path(sys.argv[1]), sys.argv[2]
    work = pathlib.Path(tempfile.mkdtemp(prefix="crane-python-check.", dir=sys.argv[3]))
    assert not pathlib.Path(crane_mujoco.__file__).is_relative_to(root / "python"), crane_mujoco.__file__
    check_one_libmujoco()
    check_rest_and_valves()
    ours = check_run_against_cli(root, crane, work)
    check_controller_loop(ours)
    check_bad_input(work)
    assert not math.isnan(ours.summary["metrics"]["static_deflection_mm"])
    shutil.rmtree(work)  # kept when a check fails, to look at
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
