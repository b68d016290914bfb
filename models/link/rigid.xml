<mujoco model="link">
  <compiler angle="radian"/>

  <option timestep="0.0001" integrator="RK4">
    <flag energy="enable"/>
  </option>

  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="1024"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.6 0.6 0.6"/>
  </visual>

  <asset>
    <texture type="skybox" colorspace="auto" name="skybox" builtin="gradient" rgb1="0.55 0.7 0.85" rgb2="0.05 0.08 0.12" width="256" height="1536"/>
    <texture type="2d" colorspace="auto" name="grid" builtin="checker" mark="edge" rgb1="0.22 0.26 0.3" rgb2="0.3 0.34 0.38" markrgb="0.6 0.6 0.6" width="300" height="300"/>
    <material name="grid" texture="grid" texuniform="true" reflectance="0.1"/>
  </asset>

  <worldbody>
    <geom name="floor" size="3 3 0.05" type="plane" material="grid"/>
    <geom name="pivot_mount" size="0.12 0.06 0.02" pos="0 0 1.04" type="box" contype="0" conaffinity="0" rgba="0.4 0.4 0.45 1"/>
    <light name="key_light" pos="0 -1 3" type="directional"/>
    <body name="link" pos="0 0 1">
      <inertial pos="0 0 -0.278656" mass="9.912" diaginertia="0.2385 0.2385 0.2385"/>
      <joint name="link_hinge" axis="0 -1 0"/>
      <geom name="link_upper_geom" size="0.03 0.23575" pos="0 0 -0.23575" type="capsule" contype="0" conaffinity="0" rgba="0.3 0.55 0.8 1" density="0"/>
      <site name="link_pivot" size="0.015" rgba="0.9 0.9 0.2 1"/>
      <site name="link_tip" size="0.012" pos="0 0 -0.4715" rgba="1 0.3 0.2 1"/>
    </body>
  </worldbody>

  <actuator>
    <general name="link_hinge_motor" joint="link_hinge" ctrlrange="-100 100" ctrllimited="true"/>
  </actuator>
</mujoco>
