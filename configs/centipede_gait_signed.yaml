# The gait loop with the paper's signed force law ([centipede] Sec. 5.2: f = m l'' acts both ways),
# i.e. input "muscles" that can push as well as pull. That tracks a 2 s cycle; real muscles
# cannot push (see centipede_gait.yaml and README "Pull-only"). Three 2 s cycles.
system: centipede
variant: limb
seed: 0
params:
  inputs_push: true
controller:
  name: gait_tracking
  cycle_s: 2.0
sim:
  duration_s: 6.0
  timestep_s: 5.0e-4
  ctrl_dt_s: 1.0e-2
  integrator: implicitfast
output:
  video: false
