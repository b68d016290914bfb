<mujoco model="centipede">
  <compiler angle="radian"/>

  <option timestep="0.0001" gravity="0 0 0" integrator="implicitfast"/>

  <statistic extent="8" center="2.5 0 6"/>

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
    <geom name="floor" size="40 40 0.05" type="plane" contype="0" conaffinity="0" material="grid"/>
    <site name="element_coxa_anchor" size="0.08" pos="-1 -3 6"/>
    <site name="element_prefemur_anchor" size="0.08" pos="-1 -1.5 6"/>
    <site name="element_femur_anchor" size="0.08" pos="-1 0 6"/>
    <site name="element_tibia_anchor" size="0.08" pos="-1 1.5 6"/>
    <site name="element_tarsus_anchor" size="0.08" pos="-1 3 6"/>
    <light name="key_light" pos="0 0 60" type="directional"/>
    <body name="element_coxa" pos="0 -3 6">
      <inertial pos="0 0 0" mass="2" diaginertia="0.001 0.001 0.001"/>
      <joint name="element_coxa_elongation" type="slide" axis="1 0 0"/>
      <geom name="element_coxa_geom" size="0.2" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 1" density="0"/>
      <site name="element_coxa_insertion" size="0.05"/>
    </body>
    <body name="element_prefemur" pos="0 -1.5 6">
      <inertial pos="0 0 0" mass="2" diaginertia="0.001 0.001 0.001"/>
      <joint name="element_prefemur_elongation" type="slide" axis="1 0 0"/>
      <geom name="element_prefemur_geom" size="0.2" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 1" density="0"/>
      <site name="element_prefemur_insertion" size="0.05"/>
    </body>
    <body name="element_femur" pos="0 0 6">
      <inertial pos="0 0 0" mass="2.5" diaginertia="0.001 0.001 0.001"/>
      <joint name="element_femur_elongation" type="slide" axis="1 0 0"/>
      <geom name="element_femur_geom" size="0.2" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 1" density="0"/>
      <site name="element_femur_insertion" size="0.05"/>
    </body>
    <body name="element_tibia" pos="0 1.5 6">
      <inertial pos="0 0 0" mass="1.7" diaginertia="0.001 0.001 0.001"/>
      <joint name="element_tibia_elongation" type="slide" axis="1 0 0"/>
      <geom name="element_tibia_geom" size="0.2" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 1" density="0"/>
      <site name="element_tibia_insertion" size="0.05"/>
    </body>
    <body name="element_tarsus" pos="0 3 6">
      <inertial pos="0 0 0" mass="1" diaginertia="0.001 0.001 0.001"/>
      <joint name="element_tarsus_elongation" type="slide" axis="1 0 0"/>
      <geom name="element_tarsus_geom" size="0.2" contype="0" conaffinity="0" rgba="0.78 0.55 0.25 1" density="0"/>
      <site name="element_tarsus_insertion" size="0.05"/>
    </body>
  </worldbody>

  <tendon>
    <spatial name="element_coxa_muscle" width="0.05" stiffness="89.0979" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1">
      <site site="element_coxa_anchor"/>
      <site site="element_coxa_insertion"/>
    </spatial>
    <spatial name="element_prefemur_muscle" width="0.05" stiffness="89.0979" damping="26.698" rgba="0.35 0.55 0.85 0.8" springlength="1">
      <site site="element_prefemur_anchor"/>
      <site site="element_prefemur_insertion"/>
    </spatial>
    <spatial name="element_femur_muscle" width="0.05" stiffness="89.1022" damping="29.85" rgba="0.35 0.55 0.85 0.8" springlength="1">
      <site site="element_femur_anchor"/>
      <site site="element_femur_insertion"/>
    </spatial>
    <spatial name="element_tibia_muscle" width="0.05" stiffness="89.1027" damping="24.615" rgba="0.35 0.55 0.85 0.8" springlength="1">
      <site site="element_tibia_anchor"/>
      <site site="element_tibia_insertion"/>
    </spatial>
    <spatial name="element_tarsus_muscle" width="0.05" stiffness="89.1042" damping="18.879" rgba="0.35 0.55 0.85 0.8" springlength="1">
      <site site="element_tarsus_anchor"/>
      <site site="element_tarsus_insertion"/>
    </spatial>
  </tendon>
</mujoco>
