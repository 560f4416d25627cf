# The follower of the group's hard-contact rehearsal (see leader_hard_contact_group.yaml): its
# own simulated arm over the kitchen scale of the hard-contact scene.
role: follower
arm: ../wam/follower.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [0.0, 1.0, 0.0, 2.14]
    relink: auto
link:
  local: 127.0.0.1:15022
  peer: 127.0.0.1:15021
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/follower_hard_contact_group
backend: sim
sim:
  scenario: ../../scenarios/hard_contact_group.yaml
