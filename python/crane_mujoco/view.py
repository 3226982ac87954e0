"""Opens the crane in MuJoCo's interactive viewer with the hydraulics live: python -m crane_mujoco.view.

The valve commands are the viewer's control sliders (right panel, "Control"): main, knuckle and
tele1 (the telescope's valve; tele2-4 are not read), each in [-1, 1]. The plugins' transducers are
the sensors ("Sensor" in the left panel). The crane starts at rest at a scenario's path start, its
chambers at their static pressures (crane_mujoco.rest; --empty: at tank pressure, the booms then
settle on the oil in the first seconds). Physics runs at real time (slower if the machine cannot keep up).
"""
import argparse
import sys
import time

import mujoco
import mujoco.viewer

import crane_mujoco


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--model", help="MJCF file (default: the package's mjcf/crane.xml)")
    p.add_argument("--scenario", default=crane_mujoco.DEFAULT_SCENARIO,
                   help="the scenario whose start the crane rests at (default: %(default)s)")
    p.add_argument("--empty", action="store_true", help="start with empty chambers instead, as the MJCF is")
    p.add_argument("--seconds", type=float, default=0.0, help="close after this long of wall time (0: when closed)")
    args = p.parse_args()
    if args.seconds < 0:
        print(f"view: --seconds {args.seconds}: must be >= 0", file=sys.stderr)
        return 2
    try:
        model = crane_mujoco.load_model(args.model)
        data = mujoco.MjData(model)
        if not args.empty:
            crane_mujoco.rest(model, data, args.scenario)
    except (FileNotFoundError, RuntimeError, ValueError) as e:
        print(f"view: {e}", file=sys.stderr)
        return 2
    steps = max(1, round(0.01 / model.opt.timestep))  # 10 ms of physics per frame
    with mujoco.viewer.launch_passive(model, data) as viewer:
        # The crane from its side, the whole reach in view.
        viewer.cam.lookat[:] = (2.8, 0.0, 1.2)
        viewer.cam.distance = 9.0
        viewer.cam.azimuth = 90.0
        viewer.cam.elevation = -10.0
        start = time.monotonic()
        while viewer.is_running() and (args.seconds == 0 or time.monotonic() - start < args.seconds):
            frame = time.monotonic()
            with viewer.lock():
                for _ in range(steps):
                    mujoco.mj_step(model, data)
            viewer.sync()
            time.sleep(max(0.0, steps * model.opt.timestep - (time.monotonic() - frame)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
