# Sweep-ready base of the C-leg quadruped bound ([cleg]): the two swept axes
# are params.incline_rad and params.leg_stiffness_n_per_m, e.g.
#   for th in 0.0 0.05 0.1 0.15; do for k in 2400 3600 4800; do
#     biosim run configs/quadruped_sweep.yaml --no-video \
#       --set params.incline_rad=$th --set params.leg_stiffness_n_per_m=$k --out runs/q_${th}_${k}
#   done; done
# The appendage (controller.back/front.appendage_*) is the run-time stiffness input.
system: quadruped
variant: planar
seed: 0
params:
  incline_rad: 0.1
  leg_stiffness_n_per_m: 3600.0
initial:
  forward_speed_m_per_s: 1.0
  clearance_m: 0.03
controller:
  name: bound
sim:
  duration_s: 10.0
  timestep_s: 1.0e-3
  ctrl_dt_s: 2.0e-3  # README "Control period"
  integrator: implicitfast
output:
  video: false
