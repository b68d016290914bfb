<mujoco model="exoskeleton">
  <compiler angle="radian"/>

  <option timestep="0.00025" integrator="RK4">
    <flag contact="disable" energy="enable"/>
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
    <geom name="floor" size="5 5 0.05" type="plane" contype="0" conaffinity="0" material="grid"/>
    <light name="key_light" pos="0.5 -2 3" type="directional"/>
    <body name="foot_s">
      <inertial pos="0.11695 0 0" mass="0.959" diaginertia="0.00346534 0.00346534 0.00346534"/>
      <joint name="phi1" axis="0 -1 0"/>
      <geom name="foot_s_upper_geom" size="0.018 0.11695" pos="0.11695 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.25 0.5 0.85 1" density="0"/>
      <site name="foot_s_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
      <site name="foot_s_end_site" size="0.012" pos="0.2339 0 0" rgba="1 0.3 0.2 1"/>
      <body name="shank_s" pos="0.2339 0 0">
        <inertial pos="0.212553 0 0" mass="3.031" diaginertia="0.0290017 0.0290017 0.0290017"/>
        <joint name="phi2" axis="0 -1 0"/>
        <geom name="shank_s_upper_geom" size="0.018 0.1918" pos="0.1918 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.25 0.5 0.85 1" density="0"/>
        <site name="shank_s_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
        <site name="shank_s_end_site" size="0.012" pos="0.3836 0 0" rgba="1 0.3 0.2 1"/>
        <body name="thigh_s" pos="0.3836 0 0">
          <inertial pos="0.278421 0 0" mass="9.912" diaginertia="0.238515 0.238515 0.238515"/>
          <joint name="phi3" axis="0 -1 0"/>
          <geom name="thigh_s_upper_geom" size="0.018 0.23575" pos="0.23575 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.25 0.5 0.85 1" density="0"/>
          <site name="thigh_s_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
          <site name="thigh_s_end_site" size="0.012" pos="0.4715 0 0" rgba="1 0.3 0.2 1"/>
          <body name="thigh_w" pos="0.4715 0 0">
            <inertial pos="0.203972 0 0" mass="9.912" diaginertia="0.266187 0.266187 0.266187"/>
            <joint name="phi4" axis="0 -1 0"/>
            <geom name="thigh_w_upper_geom" size="0.018 0.24905" pos="0.24905 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.85 0.45 0.25 1" density="0"/>
            <site name="thigh_w_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
            <site name="thigh_w_end_site" size="0.012" pos="0.4981 0 0" rgba="1 0.3 0.2 1"/>
            <body name="shank_w" pos="0.4981 0 0">
              <inertial pos="0.170289 0 0" mass="3.031" diaginertia="0.0287452 0.0287452 0.0287452"/>
              <joint name="phi5" axis="0 -1 0"/>
              <geom name="shank_w_upper_geom" size="0.018 0.19095" pos="0.19095 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.85 0.45 0.25 1" density="0"/>
              <site name="shank_w_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
              <site name="shank_w_end_site" size="0.012" pos="0.3819 0 0" rgba="1 0.3 0.2 1"/>
              <body name="foot_w" pos="0.3819 0 0">
                <inertial pos="0.1172 0 0" mass="0.959" diaginertia="0.00348017 0.00348017 0.00348017"/>
                <joint name="phi6" axis="0 -1 0"/>
                <geom name="foot_w_upper_geom" size="0.018 0.1172" pos="0.1172 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.85 0.45 0.25 1" density="0"/>
                <site name="foot_w_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
                <site name="foot_w_end_site" size="0.012" pos="0.2344 0 0" rgba="1 0.3 0.2 1"/>
              </body>
            </body>
          </body>
          <body name="body_1" pos="0.4715 0 0">
            <inertial pos="0.320356 0 0" mass="17.64" diaginertia="0.835278 0.835278 0.835278"/>
            <joint name="phi7" axis="0 -1 0"/>
            <geom name="body_1_upper_geom" size="0.025 0.25" pos="0.25 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.45 0.7 0.45 1" density="0"/>
            <site name="body_1_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
            <site name="body_1_end_site" size="0.012" pos="0.5 0 0" rgba="1 0.3 0.2 1"/>
            <body name="upper_arm_1" pos="0.5 0 0">
              <inertial pos="0.141356 0 0" mass="1.897" diaginertia="0.00924133 0.00924133 0.00924133"/>
              <joint name="phi8" axis="0 -1 0"/>
              <geom name="upper_arm_1_upper_geom" size="0.018 0.12245" pos="0.12245 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.7 0.55 0.8 1" density="0"/>
              <site name="upper_arm_1_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
              <site name="upper_arm_1_end_site" size="0.012" pos="0.2449 0 0" rgba="1 0.3 0.2 1"/>
              <body name="forearm_1" pos="0.2449 0 0">
                <inertial pos="0.164001 0 0" mass="1.561" diaginertia="0.0184622 0.0184622 0.0184622"/>
                <joint name="phi9" axis="0 -1 0"/>
                <geom name="forearm_1_upper_geom" size="0.018 0.1199" pos="0.1199 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.7 0.55 0.8 1" density="0"/>
                <site name="forearm_1_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
                <site name="forearm_1_end_site" size="0.012" pos="0.2398 0 0" rgba="1 0.3 0.2 1"/>
              </body>
            </body>
          </body>
          <body name="body_2" pos="0.4715 0 0">
            <inertial pos="0.320356 0 0" mass="17.64" diaginertia="0.835278 0.835278 0.835278"/>
            <joint name="phi12" axis="0 -1 0"/>
            <geom name="body_2_upper_geom" size="0.025 0.25" pos="0.25 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.45 0.7 0.45 1" density="0"/>
            <site name="body_2_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
            <site name="body_2_end_site" size="0.012" pos="0.5 0 0" rgba="1 0.3 0.2 1"/>
            <body name="upper_arm_2" pos="0.5 0 0">
              <inertial pos="0.141933 0 0" mass="1.897" diaginertia="0.00931696 0.00931696 0.00931696"/>
              <joint name="phi10" axis="0 -1 0"/>
              <geom name="upper_arm_2_upper_geom" size="0.018 0.12295" pos="0.12295 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.7 0.55 0.8 1" density="0"/>
              <site name="upper_arm_2_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
              <site name="upper_arm_2_end_site" size="0.012" pos="0.2459 0 0" rgba="1 0.3 0.2 1"/>
              <body name="forearm_2" pos="0.2459 0 0">
                <inertial pos="0.165394 0 0" mass="1.561" diaginertia="0.0187122 0.0187122 0.0187122"/>
                <joint name="phi11" axis="0 -1 0"/>
                <geom name="forearm_2_upper_geom" size="0.018 0.12105" pos="0.12105 0 0" quat="0.707107 0 -0.707107 0" type="capsule" contype="0" conaffinity="0" rgba="0.7 0.55 0.8 1" density="0"/>
                <site name="forearm_2_start_site" size="0.015" rgba="0.9 0.9 0.2 1"/>
                <site name="forearm_2_end_site" size="0.012" pos="0.2421 0 0" rgba="1 0.3 0.2 1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="M1" joint="phi1" ctrlrange="-1000 1000" ctrllimited="true"/>
    <general name="M2" joint="phi2" ctrlrange="-500 500" ctrllimited="true"/>
    <general name="M3" joint="phi3" ctrlrange="-400 400" ctrllimited="true"/>
    <general name="M4" joint="phi4" ctrlrange="-300 300" ctrllimited="true"/>
    <general name="M5" joint="phi5" ctrlrange="-200 200" ctrllimited="true"/>
    <general name="M6" joint="phi6" ctrlrange="-100 100" ctrllimited="true"/>
    <general name="M7" joint="phi7" ctrlrange="-400 400" ctrllimited="true"/>
    <general name="M8" joint="phi8" ctrlrange="-100 100" ctrllimited="true"/>
    <general name="M9" joint="phi9" ctrlrange="-60 60" ctrllimited="true"/>
    <general name="M10" joint="phi10" ctrlrange="-100 100" ctrllimited="true"/>
    <general name="M11" joint="phi11" ctrlrange="-60 60" ctrllimited="true"/>
    <general name="M12" joint="phi12" ctrlrange="-400 400" ctrllimited="true"/>
  </actuator>
</mujoco>
