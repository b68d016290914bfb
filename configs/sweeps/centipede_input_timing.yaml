# Input timing of the pull-only lev.tr.a/b cycle of [centipede] Fig. 9: one full
# shortening-lengthening cycle at 1/16, 1/8, 1/4 and 1/2 Hz (the duration follows the period),
# each with lev.tr.b a quarter (pi/2) or half (pi) cycle behind lev.tr.a: 4 x 2 = 8 runs.
# The faster cycles need a finer step than the base config's 2.5 ms (chosen for its 1/16 Hz
# cycle) to stay within the 1e-4 rad convergence tolerance: 1 ms here for every case.
#   biosim sweep configs/sweeps/centipede_input_timing.yaml
description: centipede inputs a, input frequency x phase of lev.tr.b
base: ../centipede_inputs_a.yaml
set: {sim.timestep_s: 1.0e-3}
zip:
  controller.frequency_hz: [0.0625, 0.125, 0.25, 0.5]
  sim.duration_s: [16.0, 8.0, 4.0, 2.0]
grid:
  controller.phase_b_rad: [1.5707963267948966, 3.141592653589793]
