# The leader of a door-opening rehearsal on simulated arms: this process simulates the leader
# alone in the door scene (its follower omitted) with the door study's operator hand on its
# tool, and links over UDP with the process of follower_door.yaml, which has the door. Once
# linked, the hand follows the study's plan (scenarios/door.yaml: 24 s, mapped to the leader as
# the lockstep run maps it); before, it holds the tool where the arm started.
#   build/bin/s4c-arm --deployment models/deploy/follower_door.yaml --duration 32 &
#   build/bin/s4c-arm --deployment models/deploy/leader_door.yaml --duration 30
role: leader
arm: ../wam/leader.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5                  # Cf of the door study (scenarios/door.yaml)
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [-0.3, -0.74, 0.0, 2.61]   # the study's start, where the hand plan begins
    relink: auto
link:
  local: 127.0.0.1:15031
  peer: 127.0.0.1:15032
realtime:
  period: 0.002
  scheduling: false
  lock_memory: false
duration: 0
log: ../../results/deploy/leader_door
backend: sim
sim:
  scenario: ../../scenarios/door.yaml
  operator: door
