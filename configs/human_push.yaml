# [human34] push recovery under the orthosis, 4 s: quiet standing (controller lqr_stand, the
# hip-strategy LQR linearised with joint limits off) and a forward horizontal force pulse on
# the pelvis COM at t = 1 s, 50 N for 0.2 s (10 N s), written to qfrc_applied so the
# recording and replays carry it. Gates (a recovery without a fall): the feet carry m g over
# the last second, ZMP inside the soles, the pelvis never below 0.8 of its standing height
# and back within 2 cm over the last second, only the feet touch; the largest dip is a report
# (README "Push"; the largest survived push: python scripts/human_push_limit.py).
system: human
variant: orthosis
seed: 0
controller: {name: lqr_stand, push_impulse_n_s: 10.0, push_start_s: 1.0, push_duration_s: 0.2}
sim: {duration_s: 4.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
