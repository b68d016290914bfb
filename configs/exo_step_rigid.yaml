# One single-support step (0.40 s) of the twelve-link exoskeleton with rigid links (the comparison baseline)
# ([exo12] Secs. III-V): the reference step tracked with the rigid model's inverse-dynamics
# feed-forward and PD gains (the comparison protocol, biosim/systems/exoskeleton/README.md).
# Table 1: biosim compare configs/exo_step_rigid.yaml configs/exo_step_deformable.yaml
system: exoskeleton
variant: rigid
seed: 0
controller:
  name: tracking
  kp_n_m_per_rad: 300.0
  kd_n_m_s_per_rad: 30.0
sim:
  duration_s: 0.4
output:
  video: true
  playback_speed: 0.25
