# [human34] quiet standing under the orthosis, 10 s: the whole-body LQR (controller
# lqr_stand) on the 8 orthosis motors and the 20 upper-body servos, the passive AFO springs at
# the ankles, subtalars and MTPs (balance from the hips and trunk: the AFO springs are weaker
# than the toppling stiffness m g h, README "Standing"); starts in the static equilibrium of
# the standing posture (knees 5 deg, hips and ankles 2.5 deg, elbows 10 deg: off the joint
# limits) with the seeded initial sway switched on (initial.perturbation_scale 1: forward
# pelvis velocity SD 0.02 m/s, trunk lean SD 0.5 deg; the seed draws them).
# Gates: the feet carry m g (1 %), ZMP inside the soles, pelvis within 2 cm, only feet touch.
system: human
variant: orthosis
seed: 0
initial: {perturbation_scale: 1.0}
controller: {name: lqr_stand}
sim: {duration_s: 10.0, timestep_s: 2.0e-3, ctrl_dt_s: 2.0e-3, integrator: implicitfast}
output: {video: true}
