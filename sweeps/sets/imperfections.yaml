# The imperfection set: the ways in which the crane a controller meets is not the nominal one,
# drawn per case by the robustness studies (`random.keys_from`). Each range's source or reason is
# in docs/model.md, "Imperfection set"; in short, beside each key. Fixed on 2026-12-18 (issue 19)
# before the studies' figures were looked at; not tuned to them.
model_overrides.deadband_scale: {uniform: [0.9, 1.1]}         # Table 6's deadbands to two digits, spools' overlap and oil temperature
model_overrides.flex_stiffness: {normal: [1.604e6, 8.02e4]}    # N m/rad, sd 5%: eq. 54 and the 56.8 mm deflection agree to ~10% of stiffness
model_overrides.flex_damping: {uniform: [1.0e4, 3.0e4]}        # N m s/rad: the paper gives none; the MJCF's 2e4 +- 50% (zeta 0.02-0.05)
model_overrides.bulk_modulus: {uniform: [1.0e9, 1.6e9]}        # Pa: the oil's 1.6e9 down to entrained air and hoses
model_overrides.cylinder_friction: {uniform: [1000, 4000]}     # N: the plugins' 2000, half to double with seals, pressure and temperature
model_overrides.telescope_friction: {uniform: [5000, 15000]}   # N: the MJCF's 10000 +- 50%, the slide pads' lubrication
sensors.pressure_bias.main_a: {uniform: [-2.0e5, 2.0e5]}       # Pa: each transducer its own offset,
sensors.pressure_bias.main_b: {uniform: [-2.0e5, 2.0e5]}       #   +-0.5% of a 400 bar span (the
sensors.pressure_bias.knuckle_a: {uniform: [-2.0e5, 2.0e5]}    #   transmitters' stated deviation)
sensors.pressure_bias.knuckle_b: {uniform: [-2.0e5, 2.0e5]}
sensors.pressure_bias.telescope_a: {uniform: [-2.0e5, 2.0e5]}
sensors.pressure_bias.telescope_b: {uniform: [-2.0e5, 2.0e5]}
sensors.seed: {integer: [1, 1000000]}                          # every case its own noise
