<mujoco model="quadruped">
  <compiler angle="radian"/>

  <option timestep="0.001" integrator="implicitfast"/>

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
    <geom name="floor" size="60 60 0.05" quat="0.99875 0 -0.0499792 0" type="plane" friction="0.35" solref="0.01" material="grid"/>
    <light name="key_light" pos="0 -1 4" type="directional"/>
    <body name="trunk">
      <inertial pos="0 0 0" mass="23" diaginertia="0.0467667 1.091 1.11438"/>
      <joint name="root_x" type="slide" axis="1 0 0"/>
      <joint name="root_z" type="slide"/>
      <joint name="root_pitch" axis="0 -1 0"/>
      <geom name="trunk_geom" size="0.45 0.06 0.05" type="box" contype="2" rgba="0.3 0.45 0.7 1"/>
      <site name="trunk_com" size="0.02" rgba="1 1 0.2 1"/>
      <body name="link1_back" pos="-0.4 0 0">
        <inertial pos="0 0 -0.1625" mass="1.7" diaginertia="0.04 0.04 0.04"/>
        <joint name="hip_back" damping="0.1" axis="0 -1 0"/>
        <geom name="link1_back_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_back" size="0.015"/>
        <body name="c_leg_mount_back" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_back" damping="0.1" axis="0 -1 0"/>
          <site name="knee_site_back" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_back">
            <inertial pos="0 0 -0.247327" mass="1.64" diaginertia="0.038 0.038 0.038"/>
            <joint name="c_leg_chord_back" type="slide" range="0 0.12" damping="88" limited="true"/>
            <geom name="c_leg_back_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_back_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_back" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_back" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
      <body name="link1_front" pos="0.4 0 0">
        <inertial pos="0 0 -0.1625" mass="1.7" diaginertia="0.04 0.04 0.04"/>
        <joint name="hip_front" damping="0.1" axis="0 -1 0"/>
        <geom name="link1_front_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_front" size="0.015"/>
        <body name="c_leg_mount_front" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_front" damping="0.1" axis="0 -1 0"/>
          <site name="knee_site_front" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_front">
            <inertial pos="0 0 -0.247327" mass="1.64" diaginertia="0.038 0.038 0.038"/>
            <joint name="c_leg_chord_front" type="slide" range="0 0.12" damping="88" limited="true"/>
            <geom name="c_leg_front_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_front_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_front" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_front" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="c_leg_stiffness_back" joint="c_leg_chord_back" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -7200"/>
    <general name="hip_back_motor" joint="hip_back" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" gear="2" biastype="affine" gainprm="80" biasprm="0 0 -1"/>
    <general name="knee_back_motor" joint="knee_back" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" gear="2" biastype="affine" gainprm="100" biasprm="0 0 -1.25"/>
    <general name="c_leg_stiffness_front" joint="c_leg_chord_front" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -7200"/>
    <general name="hip_front_motor" joint="hip_front" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" gear="2" biastype="affine" gainprm="80" biasprm="0 0 -1"/>
    <general name="knee_front_motor" joint="knee_front" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" gear="2" biastype="affine" gainprm="100" biasprm="0 0 -1.25"/>
  </actuator>
</mujoco>
