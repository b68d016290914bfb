# [human34] free walking under the orthosis: configs/human_walk.yaml without the harness and
# without the pelvis stabiliser (params.walk_aids: false); the same controller, swing
# trajectories and gains, with the loaded hips holding the pelvis pitch and roll instead
# (pelvis_kp 1000 N m/rad, pelvis_kd 100 N m s/rad, choice). A reported result, not a gate:
# steps before a fall (aim 10), README "Assisted walking".
system: human
variant: orthosis
seed: 0
params: {walk_aids: false}
controller: {name: assisted_walk, speed_m_s: 0.45, pelvis_kp_n_m_per_rad: 1000.0,
             pelvis_kd_n_m_s_per_rad: 100.0}
sim: {duration_s: 10.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
