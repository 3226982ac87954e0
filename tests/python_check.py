"""The crane in the official mujoco Python package (python/crane_mujoco.py): it loads with the
plugins, steps, its transducers read sensible pressures, and the valves drive the cylinders."""
import sys

import mujoco

import crane_mujoco


def main():
    model = crane_mujoco.load_model()
    assert model.nu == 6 and model.na == 12, (model.nu, model.na)
    data = mujoco.MjData(model)
    # 5 s closed: the hydraulics take the load (the model starts with empty chambers) and settle.
    for _ in range(5000):
        mujoco.mj_step(model, data)
    t = crane_mujoco.transducers(model, data)
    print("closed 5 s:", {k: (round(v[0], 5), round(v[1] / 1e5, 1), round(v[2] / 1e5, 1)) for k, v in t.items()})
    # The booms hang on the oil: main and knuckle a-chambers carry them, 50-250 bar.
    for circuit in ("main", "knuckle"):
        bar = t[circuit][1] / 1e5
        assert 50 < bar < 250, f"{circuit} p_a {bar:.1f} bar"
    # Open the main valve both ways: the cylinder follows (it holds still when closed).
    x0 = t["main"][0]
    for _ in range(200):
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
    print(f"main cylinder: closed {still * 1e3:+.3f} mm, after 1 s at +0.6 {out * 1e3:+.2f} mm, "
          f"then 2 s at -0.6 {back * 1e3:+.2f} mm; tip {crane_mujoco.tip(model, data)}")
    assert abs(still) < 0.5e-3, still  # still ringing a little from the start (tenths of a mm)
    assert out > 5e-3, out
    assert back < out - 10e-3, (out, back)
    # A wrong version is refused with the pinned one named.
    real = mujoco.__version__
    try:
        mujoco.__version__ = "0.0.0"
        crane_mujoco.load_plugins()
        raise AssertionError("a wrong mujoco version was accepted")
    except RuntimeError as e:
        assert crane_mujoco.PINNED in str(e), e
    finally:
        mujoco.__version__ = real
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
