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
      <inertial pos="0 0 0" mass="23" diaginertia="0.267567 1.091 1.22478"/>
      <joint name="root" type="free"/>
      <geom name="trunk_geom" size="0.45 0.18 0.05" type="box" contype="2" rgba="0.3 0.45 0.7 1"/>
      <site name="trunk_com" size="0.02" rgba="1 1 0.2 1"/>
      <body name="link1_hl" pos="-0.4 0.15 0">
        <inertial pos="0 0 -0.1625" mass="0.85" diaginertia="0.02 0.02 0.02"/>
        <joint name="hip_hl" damping="0.05" axis="0 -1 0"/>
        <geom name="link1_hl_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_hl" size="0.015"/>
        <body name="c_leg_mount_hl" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_hl" damping="0.05" axis="0 -1 0"/>
          <site name="knee_site_hl" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_hl">
            <inertial pos="0 0 -0.247327" mass="0.82" diaginertia="0.019 0.019 0.019"/>
            <joint name="c_leg_chord_hl" type="slide" range="0 0.12" damping="44" limited="true"/>
            <geom name="c_leg_hl_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hl_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_hl" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_hl" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
      <body name="link1_hr" pos="-0.4 -0.15 0">
        <inertial pos="0 0 -0.1625" mass="0.85" diaginertia="0.02 0.02 0.02"/>
        <joint name="hip_hr" damping="0.05" axis="0 -1 0"/>
        <geom name="link1_hr_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_hr" size="0.015"/>
        <body name="c_leg_mount_hr" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_hr" damping="0.05" axis="0 -1 0"/>
          <site name="knee_site_hr" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_hr">
            <inertial pos="0 0 -0.247327" mass="0.82" diaginertia="0.019 0.019 0.019"/>
            <joint name="c_leg_chord_hr" type="slide" range="0 0.12" damping="44" limited="true"/>
            <geom name="c_leg_hr_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_hr_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_hr" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_hr" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
      <body name="link1_fl" pos="0.4 0.15 0">
        <inertial pos="0 0 -0.1625" mass="0.85" diaginertia="0.02 0.02 0.02"/>
        <joint name="hip_fl" damping="0.05" axis="0 -1 0"/>
        <geom name="link1_fl_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_fl" size="0.015"/>
        <body name="c_leg_mount_fl" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_fl" damping="0.05" axis="0 -1 0"/>
          <site name="knee_site_fl" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_fl">
            <inertial pos="0 0 -0.247327" mass="0.82" diaginertia="0.019 0.019 0.019"/>
            <joint name="c_leg_chord_fl" type="slide" range="0 0.12" damping="44" limited="true"/>
            <geom name="c_leg_fl_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fl_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_fl" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_fl" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
      <body name="link1_fr" pos="0.4 -0.15 0">
        <inertial pos="0 0 -0.1625" mass="0.85" diaginertia="0.02 0.02 0.02"/>
        <joint name="hip_fr" damping="0.05" axis="0 -1 0"/>
        <geom name="link1_fr_geom" size="0.02 0.1625" pos="0 0 -0.1625" type="capsule" contype="2" rgba="0.55 0.6 0.65 1"/>
        <site name="hip_site_fr" size="0.015"/>
        <body name="c_leg_mount_fr" pos="0 0 -0.325">
          <inertial pos="0 0 0" mass="0.001" diaginertia="1e-06 1e-06 1e-06"/>
          <joint name="knee_fr" damping="0.05" axis="0 -1 0"/>
          <site name="knee_site_fr" size="0.015" rgba="1 0.3 0.2 1"/>
          <body name="c_leg_fr">
            <inertial pos="0 0 -0.247327" mass="0.82" diaginertia="0.019 0.019 0.019"/>
            <joint name="c_leg_chord_fr" type="slide" range="0 0.12" damping="44" limited="true"/>
            <geom name="c_leg_fr_arc00" size="0.012 0.0153943" pos="-0.147524 0 -0.137004" quat="0.996341 0 0.0854641 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc01" size="0.012 0.0153943" pos="-0.149625 0 -0.167559" quat="0.999857 0 -0.0168974 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc02" size="0.012 0.0153943" pos="-0.145465 0 -0.197902" quat="0.992884 0 -0.119082 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc03" size="0.012 0.0153943" pos="-0.135216 0 -0.226763" quat="0.975496 0 -0.220017 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc04" size="0.012 0.0153943" pos="-0.119309 0 -0.252935" quat="0.947875 0 -0.318644 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc05" size="0.012 0.0153943" pos="-0.0984089 0 -0.275323" quat="0.91031 0 -0.413928 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc06" size="0.012 0.0153943" pos="-0.07339 0 -0.292988" quat="0.863195 0 -0.50487 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc07" size="0.012 0.0153943" pos="-0.0452997 0 -0.305193" quat="0.807026 0 -0.590516 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc08" size="0.012 0.0153943" pos="-0.0153135 0 -0.311425" quat="0.742391 0 -0.669967 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc09" size="0.012 0.0153943" pos="0.0153135 0 -0.311425" quat="0.669967 0 -0.742391 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc10" size="0.012 0.0153943" pos="0.0452997 0 -0.305193" quat="0.590516 0 -0.807026 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc11" size="0.012 0.0153943" pos="0.07339 0 -0.292988" quat="0.50487 0 -0.863195 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc12" size="0.012 0.0153943" pos="0.0984089 0 -0.275323" quat="0.413928 0 -0.91031 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc13" size="0.012 0.0153943" pos="0.119309 0 -0.252935" quat="0.318644 0 -0.947875 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc14" size="0.012 0.0153943" pos="0.135216 0 -0.226763" quat="0.220017 0 -0.975496 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc15" size="0.012 0.0153943" pos="0.145465 0 -0.197902" quat="0.119082 0 -0.992884 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc16" size="0.012 0.0153943" pos="0.149625 0 -0.167559" quat="0.0168974 0 -0.999857 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <geom name="c_leg_fr_arc17" size="0.012 0.0153943" pos="0.147524 0 -0.137004" quat="0.0854641 0 0.996341 0" type="capsule" contype="2" friction="0.35" solref="0.01" rgba="0.85 0.55 0.2 1"/>
            <site name="c_leg_centre_fr" size="0.012" pos="0 0 -0.1625" rgba="0.2 0.9 0.3 1"/>
            <site name="c_leg_rim_fr" size="0.008" rgba="0.2 0.9 0.3 1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="c_leg_stiffness_hl" joint="c_leg_chord_hl" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -3600"/>
    <general name="hip_hl_motor" joint="hip_hl" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" biastype="affine" gainprm="80" biasprm="0 0 -2"/>
    <general name="knee_hl_motor" joint="knee_hl" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" biastype="affine" gainprm="100" biasprm="0 0 -2.5"/>
    <general name="c_leg_stiffness_hr" joint="c_leg_chord_hr" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -3600"/>
    <general name="hip_hr_motor" joint="hip_hr" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" biastype="affine" gainprm="80" biasprm="0 0 -2"/>
    <general name="knee_hr_motor" joint="knee_hr" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" biastype="affine" gainprm="100" biasprm="0 0 -2.5"/>
    <general name="c_leg_stiffness_fl" joint="c_leg_chord_fl" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -3600"/>
    <general name="hip_fl_motor" joint="hip_fl" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" biastype="affine" gainprm="80" biasprm="0 0 -2"/>
    <general name="knee_fl_motor" joint="knee_fl" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" biastype="affine" gainprm="100" biasprm="0 0 -2.5"/>
    <general name="c_leg_stiffness_fr" joint="c_leg_chord_fr" ctrlrange="0 2" ctrllimited="true" gaintype="affine" gainprm="0 -3600"/>
    <general name="hip_fr_motor" joint="hip_fr" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-80 80" biastype="affine" gainprm="80" biasprm="0 0 -2"/>
    <general name="knee_fr_motor" joint="knee_fr" ctrlrange="-1 1" ctrllimited="true" forcelimited="true" forcerange="-100 100" biastype="affine" gainprm="100" biasprm="0 0 -2.5"/>
  </actuator>
</mujoco>
