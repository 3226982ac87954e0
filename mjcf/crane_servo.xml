<mujoco model="hmf2020k4-servo">
  <!-- The crane structure with MuJoCo's built-in position servos instead of
       the hydraulics: the baseline of the plugins' cost (bench/) and of the
       oil columns' compliance (docs/model.md). -->
  <include file="crane_structure.xml"/>
  <actuator>
    <position name="main" joint="main" kp="2e7" kv="1e5" ctrlrange="-1 1.5"/>
    <position name="knuckle" joint="knuckle" kp="2e7" kv="1e5" ctrlrange="-2.3 0.3"/>
    <position name="tele1" joint="tele1" kp="2e6" kv="4e4" ctrlrange="-0.05 1.935"/>
    <position name="tele2" joint="tele2" kp="2e6" kv="4e4" ctrlrange="-0.05 2"/>
    <position name="tele3" joint="tele3" kp="2e6" kv="4e4" ctrlrange="-0.05 2.05"/>
    <position name="tele4" joint="tele4" kp="2e6" kv="4e4" ctrlrange="-0.05 2.15"/>
  </actuator>
  <sensor>
    <jointpos name="theta_m" joint="main"/>
    <jointpos name="theta_k" joint="knuckle"/>
    <framepos name="tip" objtype="site" objname="tip"/>
  </sensor>
</mujoco>
