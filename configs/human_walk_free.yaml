# [human34] free walking under the orthosis: configs/human_walk.yaml without the harness and
# without the pelvis stabiliser (params.walk_aids: false); the same controller, gait clock
# and gains. A reported result, not a gate: steps before a fall (aim 10), README
# "Assisted walking".
system: human
variant: orthosis
seed: 0
params: {walk_aids: false}
controller: {name: assisted_walk, period_s: 1.4}
sim: {duration_s: 8.0, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
