# [human34] assisted walking under the powered hip-knee orthosis (forward simulation),
# controller assisted_walk (README "Assisted walking"): a stance/swing state machine on the
# measured foot contact. The swing leg tracks the [perry] swing hip and knee curves
# (data/normal_gait_perry.csv, 62-100 % of the cycle over a 0.6 s swing) scaled to the foot
# placement, with 25 deg extra hip flexion and the shank's backward lean limited for toe
# clearance (a high-stepping swing: the AFO is passive); the swing ends at the measured
# touchdown. The stance knee is held near straight and the stance hip pushes (an extension
# torque regulating the pelvis speed to 0.45 m/s, at most 40 N m). Walking aids
# (params.walk_aids): a body-weight-support harness carrying 30 % of body weight (a vertical
# force motor on the pelvis free joint, limit 400 N) and a pelvis stabiliser standing for the
# harness frame / walker (spring-dampers on pelvis lateral position, roll, pitch and yaw;
# limits 150 N, 80 N m; no forward force). Gates: >= 10 consecutive steps, mean speed
# >= 0.3 m/s, pelvis above 0.8 of standing height, only the feet touch the ground.
system: human
variant: orthosis
seed: 0
params: {walk_aids: true}
controller: {name: assisted_walk, bws_fraction: 0.3, speed_m_s: 0.45}
sim: {duration_s: 10.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
