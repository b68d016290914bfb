# [human34] squat under the orthosis, 4 s (two cycles), forward simulation with both feet
# flat (controller squat, README "Squat"): the knee follows 5 + 20 (1 - cos 2 pi 0.5 t) deg
# (5..45 deg; 5..85 deg has no feet-flat equilibrium with the passive AFO), the hips, lumbar
# and shoulders the same 0.5 Hz sinusoid through fixed ratios, tracked by the 8 orthosis
# motors and the 20 upper-body servos (feed-forward of the quasi-static equilibrium family
# plus the lqr_stand LQR, gain-scheduled); passive AFO springs at the ankles, subtalars and
# MTPs. Gates: the GRF estimator of [human34] Eqs. 3-4 (corrected) equals both feet's summed
# contact wrench within 1 % (force / peak force; moment about the ankles' mid-point at t = 0 /
# (m g x foot length)); knee range within 15 % of the commanded 40 deg; heels and forefeet
# loaded at every sample; ZMP inside the soles; only the feet touch.
system: human
variant: orthosis
seed: 0
controller: {name: squat}
sim: {duration_s: 4.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
