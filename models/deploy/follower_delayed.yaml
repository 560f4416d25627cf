# The follower of the rehearsal over a delayed link (see leader_delayed.yaml): its own simulated
# arm in free space, the passivity controller on at this side too.
role: follower
arm: ../wam/follower.yaml          # parameters default to ../ident/follower_coulomb.yaml
controller:
  architecture: 2c-GC
  force_gain: 0.3
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  passivity: {controller: on}
  link_policy:
    sync_pose: [0.0, 0.8, 0.0, 1.6]
    relink: auto
    max_delay: 0.2
link:
  local: 127.0.0.1:15002
  peer: 127.0.0.1:15102            # the relay's socket facing the follower
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/follower_delayed
backend: sim
sim:
  scenario: ../../scenarios/free_motion_cf0.3.yaml
