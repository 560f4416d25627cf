# The follower of the door rehearsal (see leader_door.yaml): its own simulated arm in front of
# the door of the door scene, whose latch this process keeps; its log has the door's columns
# (door_angle, handle_angle, latched).
role: follower
arm: ../wam/follower.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [-0.3, -0.74, 0.0, 2.61]
    relink: auto
link:
  local: 127.0.0.1:15032
  peer: 127.0.0.1:15031
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/follower_door
backend: sim
sim:
  scenario: ../../scenarios/door.yaml
