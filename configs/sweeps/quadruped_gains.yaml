# The quadruped's gain study as one sweep (it replaces the shell loop in the comment of
# configs/quadruped_sweep.yaml): slope x leg stiffness x the speed-placement gain of the
# bound controller, 4 x 4 x 5 = 80 runs of 10 s (about 15-20 min on 2 cores).
#   biosim sweep configs/sweeps/quadruped_gains.yaml --out runs/quadruped_gains
#   biosim sweep configs/sweeps/quadruped_gains.yaml --out runs/quadruped_gains --resume
description: quadruped bound, incline x leg stiffness x speed gain (80 runs)
base: ../quadruped_sweep.yaml
grid:
  params.incline_rad: [0.0, 0.05, 0.1, 0.15]
  params.leg_stiffness_n_per_m: [2400.0, 3600.0, 4800.0, 6000.0]
  controller.speed_gain_s: [0.0, 0.026, 0.052, 0.078, 0.104]
plot:
  metrics: [distance_along_slope_m, mean_speed_m_per_s]
  x: params.incline_rad
  y: params.leg_stiffness_n_per_m
