"""The laboratory path (section 7) from Python: the three runs of scenarios/lab-path/compensated.yaml as NumPy
arrays, their tip against the unloaded run's, plotted with matplotlib into a PNG (headless).

    pip install '.[examples]'        # crane_mujoco and matplotlib
    python examples/python/lab_path.py --out lab_path.png
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402

import crane_mujoco  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--scenario", default="scenarios/lab-path/compensated.yaml",
                   help="a scenario file (default: the shipped %(default)s)")
    p.add_argument("--out", default="lab_path.png", help="the PNG to write (default: %(default)s)")
    args = p.parse_args()
    try:
        result = crane_mujoco.run(args.scenario)  # the reference runs first, the scenario's own run last
    except crane_mujoco.InputError as e:
        print(f"lab_path: {e}", file=sys.stderr)
        return 2
    runs = result.summary["runs"]
    unloaded = result.traces[runs[0]["name"]]
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
    for run in runs[1:]:
        trace = result.traces[run["name"]]
        dz_mm = (trace["tip_z_m"] - unloaded["tip_z_m"]) * 1e3
        # Named and coloured as in the video and the CLI's PNGs (crane_mujoco.PALETTE).
        ax.plot(trace["time_s"], dz_mm, label=crane_mujoco.part(run), color=crane_mujoco.colour(run))
    m = result.summary["metrics"]
    window = result.summary["motion"]["window_s"]
    ax.axvspan(window[0], window[1], color="0.92", label="the motion")
    ax.axhline(0.0, color=crane_mujoco.PALETTE["unloaded"], linewidth=0.8, label="unloaded")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("tip z - unloaded tip z [mm]")
    ax.set_title(f"{runs[-1]['name']}: static deflection {m['static_deflection_mm']:.2f} mm, "
                 f"reduction {m['reduction_pct']:.1f}%", fontsize=9)
    ax.legend(loc="lower right")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"static deflection {m['static_deflection_mm']:.3f} mm, reduction {m['reduction_pct']:.3f}%; "
          f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
