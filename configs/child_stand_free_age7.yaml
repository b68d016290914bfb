# Free-floating variant of the [child] chain, age segment 7 y (36 kg): the pelvis on a free
# joint, the six sagittal joints held at the upright pose by PD motors (kp 1000 N m/rad,
# kv 10 N m s/rad, +-300 N m), both feet on sole boxes (friction 0.9) on the floor. Started
# 1 mm above the floor, the child settles on its feet; the checks use the last second: the
# vertical ground reactions carry m g (1 %), split about 50/50, pelvis height steady.
# The do-nothing baseline: --set controller.kp_n_m_per_rad=0 controller.kv_n_m_s_per_rad=0
system: child
variant: free
seed: 0
params: {age_years: 7}
controller: {name: stand_pd}
sim: {duration_s: 2.0, timestep_s: 2.0e-3, ctrl_dt_s: 2.0e-3, integrator: RK4}
output: {video: true}
