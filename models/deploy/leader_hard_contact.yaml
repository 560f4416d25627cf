# The leader of a hard-contact rehearsal: once linked, the scenario's weight (magnitude 0) is
# hung on its tool over the scenario's load time, as in the lockstep trial; the follower
# (follower_hard_contact.yaml) presses on the kitchen scale of its own scene.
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
  local: 127.0.0.1:15011
  peer: 127.0.0.1:15012
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/leader_hard_contact
backend: sim
sim:
  scenario: ../../scenarios/hard_contact.yaml
  operator: weights
  magnitude: 0
  trial: 0
