# The follower of the free-motion rehearsal (see leader_free_motion.yaml): its own simulated
# arm in the free-motion scene, nothing touching it.
role: follower
arm: ../wam/follower.yaml          # parameters default to ../ident/follower_coulomb.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [0.0, 0.8, 0.0, 1.6]
    relink: auto
link:
  local: 127.0.0.1:15002
  peer: 127.0.0.1:15001
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/follower_free_motion
backend: sim
sim:
  scenario: ../../scenarios/free_motion.yaml   # its scene, start pose and seed
