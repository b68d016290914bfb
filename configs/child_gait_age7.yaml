# [child] Table I playback with inverse dynamics, age segment 7 y: the sagittal hip, knee and
# ankle angles follow a periodic PCHIP through every Table I value at its Perry phase midpoint
# ([perry]), the right leg from IC at t = 0, the left (stance) leg half a cycle away; the left
# foot is fixed (the paper's study). Two gait cycles (period: the age rule, README). The
# sample period 0.25 ms divides every phase time, so the table points are checked on the
# recorded run. Compare the ages: biosim compare configs/child_gait_age4.yaml configs/child_gait_age7.yaml
system: child
variant: fixed_foot
seed: 0
params: {age_years: 7}
controller: {name: table_playback}
sim: {duration_s: 1.7, timestep_s: 2.5e-4, ctrl_dt_s: 2.5e-4, integrator: RK4}
output: {video: true}
