# Centipede limb tracking the closed 9-point gait loop with the paper's recursive pipeline
# ([centipede] Sec. 5, Figs. 13-14): IK -> fork -> forces on lev.tr.a/b only.
# The 9 points are generated inside the 2-input reachable set (data/gait_loop_points.csv).
# Muscles only pull (tension >= 0), so a cycle takes 8 s: the over-damped passive network
# returns the limb slowly (README "Pull-only"). Two cycles; the checks use the second.
system: centipede
variant: limb
seed: 0
controller:
  name: gait_tracking
  cycle_s: 8.0
sim:
  duration_s: 16.0
  timestep_s: 5.0e-4
  ctrl_dt_s: 1.0e-2
  integrator: implicitfast
output:
  video: true
  playback_speed: 2.0  # the 16 s gait as an 8 s video
  shadows: false  # halves software rendering time for the 45 drawn tendons
