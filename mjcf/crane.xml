<mujoco model="hmf2020k4">
  <!-- HMF 2020K4 loader crane, planar (xz) with a fixed column, driven by the
       hydraulic plugins of plugins/ (crane.cylinder, crane.telescope). Every
       number is explained in docs/model.md. Units SI: m, Pa, m^3/s (40 L/min
       = 6.66667e-4 m^3/s, 70 L/min = 1.166667e-3 m^3/s). Valve commands
       (ctrl) are the controller's [-1, 1]. -->
  <include file="crane_structure.xml"/>
  <extension>
    <plugin plugin="crane.cylinder">
      <instance name="main">
        <!-- The linkage's numbers: the numerics main_* of crane_structure.xml. -->
        <config key="linkage" value="main"/>
        <!-- Oil, supply, valve and counterbalance valve (docs/model.md, "The pieces"): every
             value here, none in C++; substeps: the circuit's integration steps per physics step. -->
        <config key="bulk_liquid" value="1.6e9"/>
        <config key="air_fraction" value="0.005"/>
        <config key="supply_margin" value="20e5"/>
        <config key="supply_max" value="250e5"/>
        <config key="metering_dp" value="10e5"/>
        <config key="spool_omega" value="50"/>
        <config key="spool_zeta" value="0.8"/>
        <config key="cbv_dp" value="15e5"/>
        <config key="cbv_band" value="30e5"/>
        <config key="substeps" value="4"/>
        <config key="return_dp" value="10e5"/>
        <!-- 70 L/min (to the last digit: 70/60000 m^3/s). -->
        <config key="cbv_flow" value="1.1666666666666668e-3"/>
        <!-- Friction: Coulomb [N] built up over coulomb_velocity [m/s] (tanh), viscous [N s/m]. -->
        <config key="coulomb" value="2000"/>
        <config key="coulomb_velocity" value="5e-3"/>
        <config key="viscous" value="5000"/>
        <config key="bore" value="0.160"/>
        <config key="rod" value="0.100"/>
        <config key="dead_volume_a" value="0.5e-3"/>
        <config key="dead_volume_b" value="0.5e-3"/>
        <config key="rated_flow" value="6.66667e-4"/>
        <config key="deadband_out" value="0.24"/>
        <config key="deadband_in" value="-0.22"/>
        <config key="crack_pressure" value="250e5"/>
        <config key="pilot_ratio" value="8"/>
      </instance>
      <instance name="knuckle">
        <config key="linkage" value="knuckle"/>
        <!-- Oil, supply, valve and counterbalance valve (docs/model.md, "The pieces"): every
             value here, none in C++; substeps: the circuit's integration steps per physics step. -->
        <config key="bulk_liquid" value="1.6e9"/>
        <config key="air_fraction" value="0.005"/>
        <config key="supply_margin" value="20e5"/>
        <config key="supply_max" value="250e5"/>
        <config key="metering_dp" value="10e5"/>
        <config key="spool_omega" value="50"/>
        <config key="spool_zeta" value="0.8"/>
        <config key="cbv_dp" value="15e5"/>
        <config key="cbv_band" value="30e5"/>
        <config key="substeps" value="4"/>
        <config key="return_dp" value="10e5"/>
        <!-- 70 L/min (to the last digit: 70/60000 m^3/s). -->
        <config key="cbv_flow" value="1.1666666666666668e-3"/>
        <!-- Friction: Coulomb [N] built up over coulomb_velocity [m/s] (tanh), viscous [N s/m]. -->
        <config key="coulomb" value="2000"/>
        <config key="coulomb_velocity" value="5e-3"/>
        <config key="viscous" value="5000"/>
        <config key="bore" value="0.150"/>
        <config key="rod" value="0.100"/>
        <config key="dead_volume_a" value="0.5e-3"/>
        <config key="dead_volume_b" value="0.5e-3"/>
        <config key="rated_flow" value="6.66667e-4"/>
        <config key="deadband_out" value="0.20"/>
        <config key="deadband_in" value="-0.31"/>
        <config key="crack_pressure" value="250e5"/>
        <config key="pilot_ratio" value="8"/>
      </instance>
    </plugin>
    <plugin plugin="crane.telescope">
      <instance name="telescope">
        <!-- Table 5: D_i,o (bore), D_o,m (rod), h; section 5: viscous friction. -->
        <config key="bore" value="0.070 0.070 0.070 0.070"/>
        <!-- The position sensor's x_t (eq. 1) is this site's distance from tele1's origin plus
             the four stages; the strokes are the stage joints' ranges (crane_structure.xml). -->
        <config key="tip_site" value="tip"/>
        <config key="rod" value="0.055 0.055 0.050 0.050"/>
        <config key="viscous" value="2000 2100 2200 2300"/>
        <!-- Oil, supply, valve and counterbalance valve (docs/model.md, "The pieces"): every
             value here, none in C++; substeps: the circuit's integration steps per physics step. -->
        <config key="bulk_liquid" value="1.6e9"/>
        <config key="air_fraction" value="0.005"/>
        <config key="supply_margin" value="20e5"/>
        <config key="supply_max" value="250e5"/>
        <config key="metering_dp" value="10e5"/>
        <config key="spool_omega" value="50"/>
        <config key="spool_zeta" value="0.8"/>
        <config key="cbv_dp" value="15e5"/>
        <config key="cbv_band" value="30e5"/>
        <config key="substeps" value="4"/>
        <!-- Lines (cylinders' dead volumes included) and the recirculating valve (70 L/min at 10 bar). -->
        <config key="line_volume_a" value="1.0e-3"/>
        <config key="line_volume_b" value="1.0e-3"/>
        <config key="recirculation_flow" value="1.1666666666666668e-3"/>
        <config key="recirculation_dp" value="10e5"/>
        <config key="rated_flow" value="6.66667e-4"/>
        <config key="deadband_out" value="0.33"/>
        <config key="deadband_in" value="-0.33"/>
        <config key="crack_pressure" value="200e5"/>
        <config key="pilot_ratio" value="4"/>
        <config key="cbv_flow" value="1.166667e-3"/>
        <!-- Meter-out edge A to tank: 40 L/min at 26.4 bar, chosen so that the
             in-stroke, limited by the supply cut-off, lands near 1/k_ff (docs/model.md). -->
        <config key="return_dp" value="26.4e5"/>
      </instance>
    </plugin>
  </extension>
  <actuator>
    <plugin name="main" joint="main" instance="main" actdim="4" ctrlrange="-1 1"/>
    <plugin name="knuckle" joint="knuckle" instance="knuckle" actdim="4" ctrlrange="-1 1"/>
    <plugin name="tele1" joint="tele1" instance="telescope" actdim="4" ctrlrange="-1 1"/>
    <plugin name="tele2" joint="tele2" instance="telescope" actdim="0" ctrlrange="-1 1"/>
    <plugin name="tele3" joint="tele3" instance="telescope" actdim="0" ctrlrange="-1 1"/>
    <plugin name="tele4" joint="tele4" instance="telescope" actdim="0" ctrlrange="-1 1"/>
  </actuator>
  <sensor>
    <!-- [position (sensor coordinates) m, p_a Pa, p_b Pa] per circuit. -->
    <plugin name="main_cylinder" instance="main"/>
    <plugin name="knuckle_cylinder" instance="knuckle"/>
    <plugin name="telescope_cylinders" instance="telescope"/>
    <jointpos name="theta_m" joint="main"/>
    <jointpos name="theta_k" joint="knuckle"/>
    <framepos name="tip" objtype="site" objname="tip"/>
  </sensor>
</mujoco>
