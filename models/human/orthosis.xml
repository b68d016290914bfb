<mujoco model="human">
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
    <geom name="floor" size="20 20 0.05" type="plane" contype="0" material="grid"/>
    <light name="key_light" pos="0 -2 4" type="directional"/>
    <body name="pelvis" pos="0 0 0.963003">
      <inertial pos="0 0 0" mass="7.856" diaginertia="0.0477 0.0411 0.0502"/>
      <joint name="pelvis" type="free"/>
      <geom name="pelvis_geom" size="0.07 0.085" pos="0 0 -0.0914" quat="0.707107 0.707107 0 0" type="capsule" conaffinity="0" rgba="0.3 0.45 0.8 1" mass="0"/>
      <body name="thigh_r" pos="0 -0.085 -0.0914">
        <inertial pos="0 0 -0.1304" mass="9.311" diaginertia="0.1658 0.1613 0.032"/>
        <joint name="hip_flexion_r" range="-0.523599 2.0944" damping="1" axis="0 -1 0" limited="true"/>
        <joint name="hip_adduction_r" range="-0.872665 0.523599" damping="1" axis="1 0 0" limited="true"/>
        <joint name="hip_rotation_r" range="-0.698132 0.698132" damping="1" limited="true"/>
        <geom name="thigh_r_geom" size="0.06 0.1808" pos="0 0 -0.1808" type="capsule" conaffinity="0" rgba="0.3 0.45 0.8 1" mass="0"/>
        <body name="shank_r" pos="0 0 -0.3616">
          <inertial pos="0 0 -0.1915" mass="3.03" diaginertia="0.0419 0.0406 0.0049"/>
          <joint name="knee_angle_r" range="0 2.0944" damping="1" axis="0 1 0" limited="true"/>
          <geom name="shank_r_geom" size="0.045 0.21685" pos="0 0 -0.21685" type="capsule" conaffinity="0" rgba="0.3 0.45 0.8 1" mass="0"/>
          <body name="foot_r" pos="0 0 -0.4337">
            <inertial pos="0.0147774 0 -0.00537854" quat="0.984808 0 0.173648 0" mass="0.69105" diaginertia="0.00085 0.00391 0.0034"/>
            <joint name="ankle_angle_r" stiffness="115" range="-0.698132 0.523599" damping="1" axis="0 -1 0" limited="true"/>
            <joint name="subtalar_angle_r" stiffness="57" range="-0.349066 0.349066" damping="1" axis="0.939693 0 -0.34202" limited="true"/>
            <geom name="heel_r" size="0.0506 0.045 0.01" pos="-0.0108461 0 -0.066303" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <geom name="forefoot_r" size="0.0506 0.045 0.01" pos="0.0903539 0 -0.066303" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <geom name="foot_r_bone" size="0.02 0.075" pos="0.0704769 0 -0.0256515" quat="0.819152 0 -0.573576 0" type="capsule" contype="0" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <site name="heel_end_r" size="0.008" pos="-0.0614461 0 -0.076303"/>
            <body name="toes_r" pos="0.140954 0 -0.051303">
              <inertial pos="0.025 0 0" mass="0.12195" diaginertia="0.00015 0.00069 0.0006"/>
              <joint name="mtp_angle_r" stiffness="17" range="-0.523599 1.0472" damping="1" axis="0 -1 0" limited="true"/>
              <geom name="toe_pad_r" size="0.025 0.045 0.01" pos="0.025 0 -0.015" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
              <site name="toe_tip_r" size="0.008" pos="0.05 0 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="thigh_l" pos="0 0.085 -0.0914">
        <inertial pos="0 0 -0.1304" mass="9.311" diaginertia="0.1658 0.1613 0.032"/>
        <joint name="hip_flexion_l" range="-0.523599 2.0944" damping="1" axis="0 -1 0" limited="true"/>
        <joint name="hip_adduction_l" range="-0.872665 0.523599" damping="1" axis="-1 0 0" limited="true"/>
        <joint name="hip_rotation_l" range="-0.698132 0.698132" damping="1" axis="0 0 -1" limited="true"/>
        <geom name="thigh_l_geom" size="0.06 0.1808" pos="0 0 -0.1808" type="capsule" conaffinity="0" rgba="0.3 0.45 0.8 1" mass="0"/>
        <body name="shank_l" pos="0 0 -0.3616">
          <inertial pos="0 0 -0.1915" mass="3.03" diaginertia="0.0419 0.0406 0.0049"/>
          <joint name="knee_angle_l" range="0 2.0944" damping="1" axis="0 1 0" limited="true"/>
          <geom name="shank_l_geom" size="0.045 0.21685" pos="0 0 -0.21685" type="capsule" conaffinity="0" rgba="0.3 0.45 0.8 1" mass="0"/>
          <body name="foot_l" pos="0 0 -0.4337">
            <inertial pos="0.0147774 0 -0.00537854" quat="0.984808 0 0.173648 0" mass="0.69105" diaginertia="0.00085 0.00391 0.0034"/>
            <joint name="ankle_angle_l" stiffness="115" range="-0.698132 0.523599" damping="1" axis="0 -1 0" limited="true"/>
            <joint name="subtalar_angle_l" stiffness="57" range="-0.349066 0.349066" damping="1" axis="-0.939693 0 0.34202" limited="true"/>
            <geom name="heel_l" size="0.0506 0.045 0.01" pos="-0.0108461 0 -0.066303" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <geom name="forefoot_l" size="0.0506 0.045 0.01" pos="0.0903539 0 -0.066303" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <geom name="foot_l_bone" size="0.02 0.075" pos="0.0704769 0 -0.0256515" quat="0.819152 0 -0.573576 0" type="capsule" contype="0" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
            <site name="heel_end_l" size="0.008" pos="-0.0614461 0 -0.076303"/>
            <body name="toes_l" pos="0.140954 0 -0.051303">
              <inertial pos="0.025 0 0" mass="0.12195" diaginertia="0.00015 0.00069 0.0006"/>
              <joint name="mtp_angle_l" stiffness="17" range="-0.523599 1.0472" damping="1" axis="0 -1 0" limited="true"/>
              <geom name="toe_pad_l" size="0.025 0.045 0.01" pos="0.025 0 -0.015" type="box" conaffinity="0" rgba="0.25 0.25 0.3 1" mass="0"/>
              <site name="toe_tip_l" size="0.008" pos="0.05 0 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="torso" pos="0 0 0.0886">
        <inertial pos="0 0 0.2212" mass="18.963" diaginertia="0.3933 0.3067 0.1734"/>
        <joint name="lumbar_extension" range="-1.0472 0.523599" damping="1" axis="0 -1 0" limited="true"/>
        <joint name="lumbar_bending" range="-0.523599 0.523599" damping="1" axis="1 0 0" limited="true"/>
        <joint name="lumbar_rotation" range="-0.523599 0.523599" damping="1" limited="true"/>
        <geom name="torso_geom" size="0.1 0.09625" pos="0 0 0.17625" quat="0 1 0 0" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
        <body name="head" pos="0 0 0.3525">
          <inertial pos="0 0 0.1" mass="4.208" diaginertia="0.0193 0.0228 0.0179"/>
          <joint name="neck_flexion" range="-0.872665 1.0472" damping="1" axis="0 1 0" limited="true"/>
          <joint name="neck_bending" range="-0.698132 0.698132" damping="1" axis="1 0 0" limited="true"/>
          <joint name="neck_rotation" range="-1.22173 1.22173" damping="1" limited="true"/>
          <geom name="head_geom" size="0.08 0.0275" pos="0 0 0.0975" quat="0 1 0 0" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
        </body>
        <body name="upper_arm_r" pos="0 -0.17 0.3112">
          <inertial pos="0 0 -0.1496" mass="1.607" diaginertia="0.0087 0.0076 0.0025"/>
          <joint name="arm_flex_r" range="-1.0472 2.61799" damping="1" axis="0 -1 0" limited="true"/>
          <joint name="arm_add_r" range="-2.0944 0.523599" damping="1" axis="1 0 0" limited="true"/>
          <joint name="arm_rot_r" range="-1.5708 1.5708" damping="1" limited="true"/>
          <geom name="upper_arm_r_geom" size="0.04 0.13245" pos="0 0 -0.13245" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
          <body name="forearm_r" pos="0 0 -0.2649">
            <inertial pos="0 0 -0.1163" mass="0.869" diaginertia="0.0039 0.0038 0.0005"/>
            <joint name="elbow_flex_r" range="0 2.61799" damping="1" axis="0 -1 0" limited="true"/>
            <joint name="pro_sup_r" range="-1.5708 1.5708" damping="1" limited="true"/>
            <geom name="forearm_r_geom" size="0.033 0.1278" pos="0 0 -0.1278" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
            <body name="hand_r" pos="0 0 -0.2556">
              <inertial pos="0 0 -0.0765" mass="0.353" diaginertia="0.0032 0.0023 0.0013"/>
              <joint name="wrist_flex_r" range="-1.22173 1.22173" damping="1" axis="0 -1 0" limited="true"/>
              <joint name="wrist_dev_r" range="-0.436332 0.610865" damping="1" axis="1 0 0" limited="true"/>
              <geom name="hand_r_geom" size="0.025 0.089" pos="0 0 -0.089" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
            </body>
          </body>
        </body>
        <body name="upper_arm_l" pos="0 0.17 0.3112">
          <inertial pos="0 0 -0.1496" mass="1.607" diaginertia="0.0087 0.0076 0.0025"/>
          <joint name="arm_flex_l" range="-1.0472 2.61799" damping="1" axis="0 -1 0" limited="true"/>
          <joint name="arm_add_l" range="-2.0944 0.523599" damping="1" axis="-1 0 0" limited="true"/>
          <joint name="arm_rot_l" range="-1.5708 1.5708" damping="1" axis="0 0 -1" limited="true"/>
          <geom name="upper_arm_l_geom" size="0.04 0.13245" pos="0 0 -0.13245" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
          <body name="forearm_l" pos="0 0 -0.2649">
            <inertial pos="0 0 -0.1163" mass="0.869" diaginertia="0.0039 0.0038 0.0005"/>
            <joint name="elbow_flex_l" range="0 2.61799" damping="1" axis="0 -1 0" limited="true"/>
            <joint name="pro_sup_l" range="-1.5708 1.5708" damping="1" axis="0 0 -1" limited="true"/>
            <geom name="forearm_l_geom" size="0.033 0.1278" pos="0 0 -0.1278" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
            <body name="hand_l" pos="0 0 -0.2556">
              <inertial pos="0 0 -0.0765" mass="0.353" diaginertia="0.0032 0.0023 0.0013"/>
              <joint name="wrist_flex_l" range="-1.22173 1.22173" damping="1" axis="0 -1 0" limited="true"/>
              <joint name="wrist_dev_l" range="-0.436332 0.610865" damping="1" axis="-1 0 0" limited="true"/>
              <geom name="hand_l_geom" size="0.025 0.089" pos="0 0 -0.089" type="capsule" conaffinity="0" rgba="0.85 0.7 0.6 1" mass="0"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="orthosis_hip_flexion_r" joint="hip_flexion_r" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_hip_adduction_r" joint="hip_adduction_r" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_hip_rotation_r" joint="hip_rotation_r" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_knee_angle_r" joint="knee_angle_r" ctrlrange="-120 120" ctrllimited="true"/>
    <general name="orthosis_hip_flexion_l" joint="hip_flexion_l" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_hip_adduction_l" joint="hip_adduction_l" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_hip_rotation_l" joint="hip_rotation_l" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="orthosis_knee_angle_l" joint="knee_angle_l" ctrlrange="-120 120" ctrllimited="true"/>
    <general name="servo_lumbar_extension" joint="lumbar_extension" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="servo_lumbar_bending" joint="lumbar_bending" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="servo_lumbar_rotation" joint="lumbar_rotation" ctrlrange="-150 150" ctrllimited="true"/>
    <general name="servo_neck_flexion" joint="neck_flexion" ctrlrange="-20 20" ctrllimited="true"/>
    <general name="servo_neck_bending" joint="neck_bending" ctrlrange="-20 20" ctrllimited="true"/>
    <general name="servo_neck_rotation" joint="neck_rotation" ctrlrange="-20 20" ctrllimited="true"/>
    <general name="servo_arm_flex_r" joint="arm_flex_r" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_arm_add_r" joint="arm_add_r" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_arm_rot_r" joint="arm_rot_r" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_elbow_flex_r" joint="elbow_flex_r" ctrlrange="-30 30" ctrllimited="true"/>
    <general name="servo_pro_sup_r" joint="pro_sup_r" ctrlrange="-5 5" ctrllimited="true"/>
    <general name="servo_wrist_flex_r" joint="wrist_flex_r" ctrlrange="-8 8" ctrllimited="true"/>
    <general name="servo_wrist_dev_r" joint="wrist_dev_r" ctrlrange="-8 8" ctrllimited="true"/>
    <general name="servo_arm_flex_l" joint="arm_flex_l" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_arm_add_l" joint="arm_add_l" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_arm_rot_l" joint="arm_rot_l" ctrlrange="-40 40" ctrllimited="true"/>
    <general name="servo_elbow_flex_l" joint="elbow_flex_l" ctrlrange="-30 30" ctrllimited="true"/>
    <general name="servo_pro_sup_l" joint="pro_sup_l" ctrlrange="-5 5" ctrllimited="true"/>
    <general name="servo_wrist_flex_l" joint="wrist_flex_l" ctrlrange="-8 8" ctrllimited="true"/>
    <general name="servo_wrist_dev_l" joint="wrist_dev_l" ctrlrange="-8 8" ctrllimited="true"/>
  </actuator>
</mujoco>
