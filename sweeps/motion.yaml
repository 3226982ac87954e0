# Issue 24's targets for the motion (docs/controller.md, "During the motion"): with realistic
# transducers (scenarios/realistic/lab-path.yaml), on section 7's path and section 6's, the tip
# during the motion (verdict.motion_from, 3 s, to the path's end) within 5 mm of the unloaded run's
# at every sample and within 2 mm RMS, with the settled reduction kept. Met on both (exit 0) on
# 2026-12-25: lab 3.16 / 1.23 mm, sim 4.22 / 1.10;
# lab 9.35 / 3.84 and sim 5.16 / 2.82 before the defaults of that day (docs/controller.md).
base: ../scenarios/realistic/lab-path.yaml
spec:
  verdict: settled
  reduction_pct: {min: 95}
  motion_max_z_mm: {max: 5}
  motion_rms_z_mm: {max: 2}
zip:
  path.from: [[0.395, 0.6151, 4.168], [0.395, 0.615, 4.0]]   # section 7's path, section 6's
  path.to: [[0.4869, 0.6161, 2.015], [0.445, 0.665, 2.0]]
