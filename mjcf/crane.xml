<mujoco model="hmf2020k4">
  <!-- HMF 2020K4 loader crane, planar (xz) with a fixed column. Every number is
       explained in docs/model.md; the geometry must agree with
       controller/kinematics (tests/sim_model_test.cc checks it). -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="implicitfast"/>
  <size memory="4M"/>
  <visual>
    <global offwidth="1920" offheight="1080"/>
    <quality shadowsize="4096"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.55 0.58 0.6" rgb2="0.5 0.53 0.55"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>
  <default>
    <joint axis="0 -1 0"/>
    <geom contype="0" conaffinity="0" group="1"/>
    <default class="boom"><geom type="box" rgba="0.85 0.45 0.1 1"/></default>
    <default class="tele"><geom type="box" rgba="0.9 0.6 0.15 1"/></default>
    <default class="barrel"><geom type="cylinder" size="0.07" rgba="0.3 0.3 0.32 1"/></default>
    <default class="rod"><geom type="cylinder" size="0.035" rgba="0.85 0.85 0.88 1"/></default>
    <default class="link"><geom type="capsule" size="0.03" rgba="0.25 0.25 0.28 1"/></default>
  </default>
  <worldbody>
    <light name="sun" pos="2 -6 8" dir="-0.2 0.6 -0.8" directional="true" castshadow="true"/>
    <geom name="floor" type="plane" size="12 6 0.1" material="grid" group="0"/>
    <body name="column">
      <geom name="column" type="box" pos="-0.2 0 0.75" size="0.17 0.17 0.75" rgba="0.85 0.45 0.1 1"/>
      <geom name="column_head" type="box" pos="-0.25 0 1.5" size="0.12 0.15 0.12" rgba="0.85 0.45 0.1 1"/>
      <geom name="base" type="box" pos="-0.1 0 0.05" size="0.6 0.5 0.05" rgba="0.3 0.3 0.3 1"/>
      <body name="main_barrel" pos="-0.118046 0 0.060761">
        <joint name="main_barrel"/>
        <inertial pos="0.072119 0 0.469493" mass="50" fullinertia="3.736 3.822 0.2078 0 -0.5551 0"/>
        <geom class="barrel" fromto="0 0 0 0.144238 0 0.938987"/>
        <body name="main_rod">
          <joint name="main_rod" type="slide" axis="0.15183 0 0.988407" ref="0.306183" range="0.06 0.76"/>
          <inertial pos="0.127717 0 0.831431" mass="25" fullinertia="1.656 1.695 0.05404 0 -0.2521 0"/>
          <geom class="rod" fromto="0.059393 0 0.386648 0.19604 0 1.276215"/>
          <site name="main_pin_rod" pos="0.19604 0 1.276215" size="0.01"/>
        </body>
      </body>
      <body name="main_rocker" pos="-0.380359 0 1.510217">
        <joint name="main_rocker"/>
        <inertial pos="0.229177 0 -0.086621" mass="15" fullinertia="0.04384 0.3035 0.2664 0 0.09814 0"/>
        <geom class="link" fromto="0 0 0 0.458353 0 -0.173241"/>
        <site name="main_pin_rocker" pos="0.458353 0 -0.173241" size="0.01"/>
      </body>
      <body name="main_boom" pos="-0.25 0 1.569">
        <joint name="main" range="-0.95 1.45"/>
        <inertial pos="1.2 0 0.035" mass="220" diaginertia="2.171 107 106.3"/>
        <geom class="boom" pos="1.2 0 0.035" size="1.3 0.1 0.14"/>
        <body name="main_coupler" pos="0.334273 0 -0.062141">
          <joint name="main_coupler"/>
          <inertial pos="-0.003139 0 -0.084942" mass="8" fullinertia="0.02104 0.02107 0.003624 0 -0.0006447 0"/>
          <geom class="link" fromto="0 0 0 -0.006279 0 -0.169884"/>
          <site name="main_pin_coupler" pos="-0.006279 0 -0.169884" size="0.01"/>
        </body>
        <body name="knuckle_barrel" pos="0.776052 0 -0.216346">
          <joint name="knuckle_barrel"/>
          <inertial pos="0.549142 0 0.030709" mass="45" fullinertia="0.1091 4.585 4.571 0 -0.2503 0"/>
          <geom class="barrel" size="0.065" fromto="0 0 0 1.098284 0 0.061417"/>
          <body name="knuckle_rod">
            <joint name="knuckle_rod" type="slide" axis="0.99844 0 0.055834" ref="0.738392" range="0.09 0.8"/>
            <inertial pos="1.396211 0 0.078078" mass="22" fullinertia="0.01755 2.027 2.021 0 -0.1124 0"/>
            <geom class="rod" size="0.032" fromto="0.87203 0 0.048765 1.920392 0 0.107391"/>
            <site name="knuckle_pin_rod" pos="1.920392 0 0.107391" size="0.01"/>
          </body>
        </body>
        <body name="knuckle_rocker" pos="2.339483 0 0.226722">
          <joint name="knuckle_rocker"/>
          <inertial pos="0.17848 0 -0.167839" mass="15" fullinertia="0.146 0.3035 0.1642 0 0.1481 0"/>
          <geom class="link" fromto="0 0 0 0.356961 0 -0.335677"/>
          <site name="knuckle_pin_rocker" pos="0.356961 0 -0.335677" size="0.01"/>
        </body>
        <body name="knuckle_boom" pos="2.4 0 0.07">
          <joint name="knuckle" range="-2.25 0.25"/>
          <inertial pos="1.15 0 -0.05" mass="200" diaginertia="1.933 105.3 105"/>
          <geom class="boom" pos="1.15 0 -0.06" size="1.28 0.11 0.13"/>
          <geom name="winch" type="cylinder" pos="0.6 0 0.2" size="0.12 0.14" zaxis="0 1 0" rgba="0.2 0.2 0.22 1"/>
          <body name="knuckle_coupler" pos="0.277381 0 0.038210">
            <joint name="knuckle_coupler"/>
            <inertial pos="0.009532 0 -0.108582" mass="8" fullinertia="0.03325 0.03348 0.003829 0 0.002603 0"/>
            <geom class="link" fromto="0 0 0 0.019063 0 -0.217165"/>
            <site name="knuckle_pin_coupler" pos="0.019063 0 -0.217165" size="0.01"/>
          </body>
          <body name="telescope_carrier" pos="1.429 0 -0.093">
            <joint name="flex" stiffness="9.05e5" damping="1.2e4"/>
            <inertial pos="0 0 0" mass="2" diaginertia="0.01 0.01 0.01"/>
            <body name="tele1" pos="1 0 0">
              <joint name="tele1" type="slide" axis="1 0 0" range="-0.005 1.89"/>
              <inertial pos="-0.900 0 0" mass="125" diaginertia="0.8802 55.61 55.48"/>
              <geom class="tele" size="1.150 0.095 0.110" pos="-0.900 0 0"/>
              <body name="tele2">
                <joint name="tele2" type="slide" axis="1 0 0" range="-0.005 1.955"/>
                <inertial pos="-0.650 0 0" mass="110" diaginertia="0.5656 48.82 48.73"/>
                <geom class="tele" size="1.150 0.080 0.095" pos="-0.650 0 0"/>
                <body name="tele3">
                  <joint name="tele3" type="slide" axis="1 0 0" range="-0.005 2.005"/>
                  <inertial pos="-0.400 0 0" mass="95" diaginertia="0.3365 42.08 42.01"/>
                  <geom class="tele" size="1.150 0.065 0.080" pos="-0.400 0 0"/>
                  <body name="tele4">
                    <joint name="tele4" type="slide" axis="1 0 0" range="-0.005 2.105"/>
                    <inertial pos="-0.150 0 0" mass="80" diaginertia="0.1793 35.38 35.33"/>
                    <geom class="tele" size="1.150 0.050 0.065" pos="-0.150 0 0"/>
                    <site name="tip" pos="1 0 0" size="0.03" rgba="1 0 0 1"/>
                    <body name="hook" pos="1 0 0">
                      <joint name="swing" axis="0 -1 0" damping="50"/>
                      <inertial pos="0 0 -1.5" mass="15" diaginertia="0.05 0.05 0.05"/>
                      <geom name="rope" type="capsule" fromto="0 0 0 0 0 -1.4" size="0.008" rgba="0.2 0.2 0.2 1"/>
                      <geom name="hook" type="sphere" pos="0 0 -1.5" size="0.08" rgba="0.8 0.8 0.1 1"/>
                      <body name="payload" pos="0 0 -1.8">
                        <inertial pos="0 0 0" mass="581" diaginertia="16.43 16.43 19.61"/>
                        <geom name="payload" type="box" size="0.225 0.225 0.185" rgba="0.45 0.45 0.5 1"/>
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
  </worldbody>
  <equality>
    <joint name="main_rocker_follows" joint1="main_rocker" joint2="main" polycoef="-0.00011000609 0.72510944 -0.0086016834 -0.023319517 0.016230336"/>
    <joint name="main_coupler_follows" joint1="main_coupler" joint2="main" polycoef="-0.00084528796 -0.62363151 0.27273398 -0.018395335 0.016104953"/>
    <joint name="main_barrel_follows" joint1="main_barrel" joint2="main" polycoef="0.00058838094 -0.058934562 0.10712311 -0.014987794 -0.0029383253"/>
    <joint name="main_rod_follows" joint1="main_rod" joint2="main" polycoef="0.0000165 0.34654692 0.024443062 -0.045016486 0.011568815"/>
    <joint name="knuckle_rocker_follows" joint1="knuckle_rocker" joint2="knuckle" polycoef="0.0015472563 0.85702007 0.26895962 0.13289723 0.023469758"/>
    <joint name="knuckle_coupler_follows" joint1="knuckle_coupler" joint2="knuckle" polycoef="0.003040488 0.50040875 0.52813604 0.14911644 0.027129706"/>
    <joint name="knuckle_barrel_follows" joint1="knuckle_barrel" joint2="knuckle" polycoef="0.00054345537 0.14963856 0.08212482 0.021898561 0.0062660602"/>
    <joint name="knuckle_rod_follows" joint1="knuckle_rod" joint2="knuckle" polycoef="-0.000264 0.30486473 0.020281959 0.023338554 0.0073561272"/>
  </equality>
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
