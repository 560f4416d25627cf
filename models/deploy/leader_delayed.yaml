# The leader of a rehearsal over a delayed link (docs/deploy.md, "Over a delayed link"): free
# motion at Cf = 0.3 with the channel's passivity controller on (controller/teleop/passivity.h)
# and max_delay raised over the path's one-way delay, to run through s4c-relay with --delay.
#   build/bin/s4c-relay --leader-listen 127.0.0.1:15101 --follower-listen 127.0.0.1:15102 --delay 50 &
#   build/bin/s4c-arm -d models/deploy/follower_delayed.yaml --duration 25 &
#   build/bin/s4c-arm -d models/deploy/leader_delayed.yaml --duration 23
role: leader
arm: ../wam/leader.yaml            # parameters default to ../ident/leader_coulomb.yaml
controller:
  architecture: 2c-GC              # 4c-DC also stays up at 50 ms with the controller on (docs/deploy.md)
  force_gain: 0.3                  # Cf, as scenarios/free_motion_cf0.3.yaml
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  passivity: {controller: on}      # dissipate what the observer finds the channel generated
  link_policy:
    sync_pose: [0.0, 0.8, 0.0, 1.6]   # the scenario's start, where both arms begin
    relink: auto
    max_delay: 0.2                 # [s] one way: over the path's 50 ms and its cycles of slack
link:
  local: 127.0.0.1:15001
  peer: 127.0.0.1:15101            # the relay's socket facing the leader
realtime:
  period: 0.002
  scheduling: false                # a shared machine; true (with the rights) on the arms' computer
  lock_memory: false
duration: 0                        # until SIGINT / SIGTERM
log: ../../results/deploy/leader_delayed
backend: sim
sim:
  scenario: ../../scenarios/free_motion_cf0.3.yaml
  operator: free_motion
  magnitude: 0
  trial: 0
