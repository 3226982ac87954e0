<!-- The crane structure shared by crane.xml (hydraulic) and crane_servo.xml. -->
<mujoco model="hmf2020k4-structure">
  <!-- HMF 2020K4 loader crane, planar (xz) with a fixed column. Every number is
       explained in docs/model.md. These are the plant's numbers: the controller
       carries its own nominal crane (controller/kinematics/nominal.h), and
       tests/sim_model_test.cc checks that the shipped plant agrees with it. -->
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.001" integrator="Euler">
    <flag contact="disable" />
  </option>
  <size memory="4M" />
  <visual>
    <global offwidth="1920" offheight="1080" />
    <quality shadowsize="4096" />
  </visual>
  <custom>
    <!-- The cylinder linkages of Figure 8 (eq. 22-28), read by the cylinder plugin
         and sim::Crane (plugins/plant_linkage.h; docs/model.md, "Linkages"):
         NAME_linkage: la lb lc ld lf lg [m], offset theta~ of eq. 28 [rad] (Table 3);
         NAME_linkage_base: direction of Q->P (the cylinder's base pin) in the parent's plane frame [rad];
         NAME_cylinder: pin-to-pin length at position-sensor zero, retracted stop, extended stop
         (sensor coordinates) [m]. The joint Q is the joint's body position. -->
    <numeric name="main_linkage" data="1.473 1.514 0.143 0.490 0.170 0.340 1.29973" />
    <numeric name="main_linkage_base" data="-1.4835298641951802" />  <!-- -85 deg -->
    <numeric name="main_cylinder" data="0.985 0.060 0.760" />
    <numeric name="knuckle_linkage" data="1.625 1.649 0.168 0.490 0.218 0.280 3.10395" />
    <numeric name="knuckle_linkage_base" data="3.3161255787892263" />  <!-- 190 deg -->
    <numeric name="knuckle_cylinder" data="1.185 0.090 0.800" />
  </custom>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.55 0.58 0.6" rgb2="0.5 0.53 0.55" />
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1" />
  </asset>
  <default>
    <joint axis="0 -1 0" solreflimit="0.004 1" />
    <default class="stage">
      <!-- Coulomb friction as a stiff soft constraint: docs/model.md, "The telescopic circuit". -->
      <joint type="slide" axis="1 0 0" frictionloss="10000" solimpfriction="0.9999 0.9999 0.001" solreffriction="0.002 1" />
    </default>
    <geom contype="0" conaffinity="0" group="1" />
    <default class="boom">
      <geom type="box" rgba="0.85 0.45 0.1 1" />
    </default>
    <default class="tele">
      <geom type="box" rgba="0.9 0.6 0.15 1" />
    </default>
    <default class="barrel">
      <geom type="cylinder" size="0.07" rgba="0.3 0.3 0.32 1" />
    </default>
    <default class="rod">
      <geom type="cylinder" size="0.035" rgba="0.85 0.85 0.88 1" />
    </default>
    <default class="link">
      <geom type="capsule" size="0.03" rgba="0.25 0.25 0.28 1" />
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="2 -6 8" dir="-0.2 0.6 -0.8" directional="true" castshadow="true" />
    <!-- Drawn only: the laboratory floor 2.6 m below the column base, on a
         pedestal, so that the payload (1.8 m below the tip) hangs above it. -->
    <geom name="floor" type="plane" pos="0 0 -2.6" size="12 6 0.1" material="grid" group="0" />
    <geom name="pedestal" type="box" pos="-0.1 0 -1.3" size="0.5 0.4 1.3" rgba="0.35 0.35 0.38 1" group="0" />
    <body name="column">
      <geom name="column" type="box" pos="-0.2 0 0.75" size="0.17 0.17 0.75" rgba="0.85 0.45 0.1 1" />
      <geom name="column_head" type="box" pos="-0.25 0 1.5" size="0.12 0.15 0.12" rgba="0.85 0.45 0.1 1" />
      <geom name="base" type="box" pos="-0.1 0 0.05" size="0.6 0.5 0.05" rgba="0.3 0.3 0.3 1" />
      <body name="main_boom" pos="-0.25 0 1.569">
        <joint name="main" range="-0.866114 1.399528" />
        <inertial pos="1.316 0 -0.004" mass="310" diaginertia="3.5 148.4 147.5" />
        <geom class="boom" pos="1.2 0 0.035" size="1.3 0.1 0.14" />
        <body name="knuckle_boom" pos="2.4 0 0.07">
          <joint name="knuckle" range="-2.198560 0.200887" />
          <inertial pos="1.117 0 -0.051" mass="208" diaginertia="1.95 111 110.7" />
          <geom class="boom" pos="1.15 0 -0.06" size="1.28 0.11 0.13" />
          <geom name="winch" type="cylinder" pos="0.6 0 0.2" size="0.12 0.14" zaxis="0 1 0" rgba="0.2 0.2 0.22 1" />
          <body name="telescope_carrier" pos="0.429 0 -0.093">
            <joint name="flex" stiffness="1.604e6" damping="2e4" />
            <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01" />
            <body name="tele1" pos="2.0 0 0">
              <joint name="tele1" class="stage" range="0 1.885" />
              <inertial pos="-0.900 0 0" mass="125" diaginertia="0.8802 55.61 55.48" />
              <geom class="tele" size="1.150 0.095 0.110" pos="-0.900 0 0" />
              <body name="tele2">
                <joint name="tele2" class="stage" range="0 1.95" />
                <inertial pos="-0.650 0 0" mass="110" diaginertia="0.5656 48.82 48.73" />
                <geom class="tele" size="1.150 0.080 0.095" pos="-0.650 0 0" />
                <body name="tele3">
                  <joint name="tele3" class="stage" range="0 2" />
                  <inertial pos="-0.400 0 0" mass="95" diaginertia="0.3365 42.08 42.01" />
                  <geom class="tele" size="1.150 0.065 0.080" pos="-0.400 0 0" />
                  <body name="tele4">
                    <joint name="tele4" class="stage" range="0 2.1" />
                    <inertial pos="-0.150 0 0" mass="80" diaginertia="0.1793 35.38 35.33" />
                    <geom class="tele" size="1.150 0.050 0.065" pos="-0.150 0 0" />
                    <site name="tip" pos="1 0 0" size="0.03" rgba="1 0 0 1" />
                    <body name="hook" pos="1 0 0">
                      <joint name="swing" axis="0 -1 0" damping="50" />
                      <inertial pos="0 0 -1.5" mass="15" diaginertia="0.05 0.05 0.05" />
                      <geom name="rope" type="capsule" fromto="0 0 0 0 0 -1.4" size="0.008" rgba="0.2 0.2 0.2 1" />
                      <geom name="hook" type="sphere" pos="0 0 -1.5" size="0.08" rgba="0.8 0.8 0.1 1" />
                      <body name="payload" pos="0 0 -1.8">
                        <inertial pos="0 0 0" mass="581" diaginertia="16.43 16.43 19.61" />
                        <geom name="payload" type="box" size="0.225 0.225 0.185" rgba="0.45 0.45 0.5 1" />
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- Linkages: drawn only, placed every frame by the exact kinematics (sim::Crane::PoseLinkages);
         their masses are lumped into the booms (docs/model.md). -->
    <body name="main_barrel" mocap="true" pos="-0.118046 0 0.060761">
      <geom class="barrel" fromto="0 0 0 0.144238 0 0.938987" />
    </body>
    <body name="main_rod" mocap="true" pos="-0.118046 0 0.060761">
      <geom class="rod" fromto="0.059393 0 0.386648 0.19604 0 1.276215" />
      <site name="main_pin_rod" pos="0.19604 0 1.276215" size="0.01" />
    </body>
    <body name="main_rocker" mocap="true" pos="-0.380359 0 1.510217">
      <geom class="link" fromto="0 0 0 0.458353 0 -0.173241" />
      <site name="main_pin_rocker" pos="0.458353 0 -0.173241" size="0.01" />
    </body>
    <body name="main_coupler" mocap="true" pos="0.084273 0 1.506859">
      <geom class="link" fromto="0 0 0 -0.006279 0 -0.169884" />
      <site name="main_pin_coupler" pos="-0.006279 0 -0.169884" size="0.01" />
    </body>
    <body name="knuckle_barrel" mocap="true" pos="0.526052 0 1.352654">
      <geom class="barrel" size="0.065" fromto="0 0 0 1.098284 0 0.061417" />
    </body>
    <body name="knuckle_rod" mocap="true" pos="0.526052 0 1.352654">
      <geom class="rod" size="0.032" fromto="0.87203 0 0.048765 1.920392 0 0.107391" />
      <site name="knuckle_pin_rod" pos="1.920392 0 0.107391" size="0.01" />
    </body>
    <body name="knuckle_rocker" mocap="true" pos="2.089483 0 1.795722">
      <geom class="link" fromto="0 0 0 0.356961 0 -0.335677" />
      <site name="knuckle_pin_rocker" pos="0.356961 0 -0.335677" size="0.01" />
    </body>
    <body name="knuckle_coupler" mocap="true" pos="2.427381 0 1.677210">
      <geom class="link" fromto="0 0 0 0.019063 0 -0.217165" />
      <site name="knuckle_pin_coupler" pos="0.019063 0 -0.217165" size="0.01" />
    </body>
  </worldbody>
</mujoco>