# [human34] push recovery under the orthosis, 4 s: quiet standing (controller lqr_stand, the
# hip-strategy LQR linearised with joint limits off) and a forward horizontal force pulse on
# the pelvis COM at t = 1 s, 5 N s over 0.1 s (50 N), written to qfrc_applied so the
# recording and replays carry it. Gates as for standing: the feet carry m g over the last
# second, ZMP inside the soles, pelvis within 2 cm, only the feet touch (README "Push").
system: human
variant: orthosis
seed: 0
controller: {name: lqr_stand, push_impulse_n_s: 5.0, push_start_s: 1.0, push_duration_s: 0.1}
sim: {duration_s: 4.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
