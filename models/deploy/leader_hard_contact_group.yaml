# The leader of a hard-contact rehearsal as the paper's group ran it (scenarios/
# hard_contact_group.yaml): its first weight (3 lb) on the tool, mounted at once when the side
# has linked (the scenario's load_time is 0; the lockstep trial mounts it from its start, which
# is linked). The follower (follower_hard_contact_group.yaml) presses on the kitchen scale.
# In hard_contact.yaml the 0.5 kg weight leaves the follower hovering above the scale, in the
# lockstep too (docs/teleoperation.md); here the follower presses from the start.
role: leader
arm: ../wam/leader.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [0.0, 1.0, 0.0, 2.14]   # the scenario's start: the follower's flange 1.5 cm above the platen
    relink: auto
link:
  local: 127.0.0.1:15021
  peer: 127.0.0.1:15022
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/leader_hard_contact_group
backend: sim
sim:
  scenario: ../../scenarios/hard_contact_group.yaml
  operator: weights
  magnitude: 0                     # 3 lb; 1: 5 lb
  trial: 0
