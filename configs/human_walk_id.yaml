# [human34] inverse dynamics of walking (prescribed motion): [perry] normal-gait hip/knee/ankle
# angles on both legs (left half a cycle after the right), arms from the table's shoulder and
# elbow columns, the pelvis level at standing height moving forward at 0.95 m/s, two cycles
# of 1.1 s. No floor contact (params.floor_contact: false): the pelvis residual force is the
# ground reaction the feet would have to supply (README "Walking inverse dynamics").
system: human
variant: orthosis
seed: 0
params: {floor_contact: false}
controller: {name: gait_playback, period_s: 1.1, speed_m_s: 0.95}
sim: {duration_s: 2.2, timestep_s: 1.0e-3, ctrl_dt_s: 1.0e-3, integrator: implicitfast}
output: {video: true}
