# Definition 2 / Table 2 of [centipede]: the five isolated muscle elements
# (segment mass m_i, damping C_i, K* = C_i^2/4m_i) released from W = 2 mm at l' = lambda W.
system: centipede
variant: elements
seed: 0
controller:
  name: passive
sim:
  duration_s: 2.0
  timestep_s: 5.0e-4
  ctrl_dt_s: 1.0e-2
  integrator: implicitfast
output:
  video: false
