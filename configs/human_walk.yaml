# [human34] assisted walking under the powered hip-knee orthosis (forward simulation): the
# orthosis tracks the [perry] normal-gait hip and knee angles (data/normal_gait_perry.csv) on
# a 1.4 s gait-table clock (controller assisted_walk), the AFO is passive, the upper-body
# servos hold the posture. Walking aids (params.walk_aids): a body-weight-support harness
# carrying 30 % of body weight (a vertical force motor on the pelvis free joint, limit
# 400 N) and a pelvis stabiliser standing for the harness frame / walker (spring-dampers on
# pelvis lateral position, roll, pitch and yaw; limits 150 N, 80 N m). The forward speed
# emerges. Gates: >= 10 consecutive steps, mean speed >= 0.3 m/s, pelvis above 0.8 of
# standing height, only the feet touch the ground (README "Assisted walking"). The stance-hip
# pelvis hold is off here (the stabiliser holds the pelvis; with it on, the model falls at
# 3.6 s). Result at present: the gates FAIL (README).
system: human
variant: orthosis
seed: 0
params: {walk_aids: true}
controller: {name: assisted_walk, period_s: 1.4, bws_fraction: 0.3, pelvis_kp_n_m_per_rad: 0.0,
             pelvis_kd_n_m_s_per_rad: 0.0}
sim: {duration_s: 8.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
