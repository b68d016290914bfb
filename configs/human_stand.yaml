# [human34] quiet standing under the orthosis, 3 s: the whole-body LQR (controller
# lqr_stand) on the 8 orthosis motors and the 20 upper-body servos, the passive AFO springs at
# the ankles, subtalars and MTPs; starts at rest in the static equilibrium of the standing
# posture (knees 5 deg, hips and ankles 2.5 deg, elbows 10 deg: off the joint limits).
# Gates: the feet carry m g (1 %), ZMP inside the soles, pelvis within 2 cm, only feet touch.
system: human
variant: orthosis
seed: 0
controller: {name: lqr_stand}
sim: {duration_s: 3.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
