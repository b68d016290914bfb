# [human34] free walking under the orthosis: configs/human_walk.yaml without the harness and
# without the pelvis stabiliser (params.walk_aids: false), no external force: only the
# orthosis motors, the upper-body servos and the passive AFO. The same controller, with the
# loaded hips holding the pelvis pitch and roll (pelvis_kp 1000 N m/rad, pelvis_kd
# 100 N m s/rad) and a capture-point balance strategy (README "Assisted walking"; all values
# are choices): a weight shift over the right foot before the first swing (both hip
# adductions drive the COM toward the stance ankle, COM PD 30 1/s^2 and 8 1/s, over at most
# 1 s; lift-off once the lateral capture point is 3 cm medial of the ankle); capture-point
# foot placement on the linear inverted pendulum (omega = sqrt(g / z_com), pivot the
# measured ZMP) in the frontal plane by the swing-hip adduction (2.5 cm outward of the
# capture point predicted to the end of the swing, step width 0.15-0.40 m, 200 N m per m)
# and in the sagittal plane by an ankle path solved by two-link inverse kinematics (10 cm
# foot lift, the ankle behind the predicted capture point by the steady-gait offset of
# 0.3 m/s, steps -0.1..0.5 m); a shorter swing (0.45 s, 133 steps/min), a stiffer swing hip
# (800 N m/rad, 40 N m s/rad), a 3 deg forward trunk lean. A reported result, not a gate:
# steps before a fall (aim 10).
system: human
variant: orthosis
seed: 0
params: {walk_aids: false}
controller: {name: assisted_walk, speed_m_s: 0.3, swing_s: 0.45,
             pelvis_kp_n_m_per_rad: 1000.0, pelvis_kd_n_m_s_per_rad: 100.0,
             trunk_lean_deg: 3.0, hip_kp_n_m_per_rad: 800.0, hip_kd_n_m_s_per_rad: 40.0,
             touchdown_phase: 0.8, touchdown_ahead: false,
             shift_s: 1.0, shift_inset_m: 0.03, shift_kp_per_s2: 30.0, shift_kd_per_s: 8.0,
             cp_pivot: zmp, cp_placement: true, cp_offset_m: 0.025, step_width_min_m: 0.15,
             step_width_max_m: 0.40, placement_kp_n_m_per_m: 200.0,
             cp_sagittal: true, step_length_min_m: -0.1, step_length_max_m: 0.5,
             swing_ik: true, swing_height_m: 0.1, swing_press_m: 0.02,
             clearance_end_phase: 0.7}
sim: {duration_s: 10.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
