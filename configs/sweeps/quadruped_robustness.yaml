# Robustness of the C-leg bound ([cleg] Sec. 3.3) to slope, leg stiffness and body mass:
# 3 x 2 x 2 = 12 runs of 10 s (about 2-3 min on 2 cores).
#   biosim sweep configs/sweeps/quadruped_robustness.yaml
description: quadruped bound, incline x leg stiffness x body mass
base: ../quadruped_sweep.yaml
grid:
  params.incline_rad: [0.0, 0.1, 0.15]
  params.leg_stiffness_n_per_m: [3000.0, 4200.0]
  params.body_mass_kg: [20.0, 26.0]
plot:
  metrics: [distance_along_slope_m, stride_frequency_hz]
  x: params.incline_rad
  y: params.leg_stiffness_n_per_m
