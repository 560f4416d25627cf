# The leader of a free-motion rehearsal on simulated arms: this process simulates the leader
# alone (its scene's follower omitted), paced at 500 Hz, and links over UDP with the process of
# follower_free_motion.yaml. Once linked, the operator's torques of the free-motion scenario
# (magnitude 0, trial 0: the lockstep trial's torques, phase and scene seed included) drive it.
#   build/bin/s4c-arm --deployment models/deploy/follower_free_motion.yaml &
#   build/bin/s4c-arm --deployment models/deploy/leader_free_motion.yaml --duration 12
role: leader
arm: ../wam/leader.yaml            # parameters default to ../ident/leader_coulomb.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5                  # Cf (Table II)
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:                     # deployment defaults: steady 0.2 s, poses within 0.05 rad, ramp 0.5 s
    sync_pose: [0.0, 0.8, 0.0, 1.6]   # the scenario's start, where both arms begin
    relink: auto
link:
  local: 127.0.0.1:15001
  peer: 127.0.0.1:15002
realtime:
  period: 0.002
  scheduling: false                # a shared machine; true (with the rights) on the arms' computer
  lock_memory: false
duration: 0                        # until SIGINT / SIGTERM
log: ../../results/deploy/leader_free_motion
backend: sim
sim:
  scenario: ../../scenarios/free_motion.yaml
  operator: free_motion
  magnitude: 0
  trial: 0
