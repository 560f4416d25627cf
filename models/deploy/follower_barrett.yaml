# The follower on the lab's 7-DOF WAM (s4c-arm-barrett, docs/libbarrett.md): the controller
# block of follower_free_motion.yaml, over the lab network to the leader's PC
# (leader_barrett.yaml). s4c commands J1-J4; the adapter holds the wrist J5-J7 where it starts.
#   follower PC: build/bin/s4c-arm-barrett --deployment models/deploy/follower_barrett.yaml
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
  local: 10.0.0.2:15002            # the follower PC's address on the arms' network
  peer: 10.0.0.1:15001             # the leader PC's
realtime:
  period: 0.002
duration: 0
log: ../../results/deploy/follower_barrett
backend: barrett
barrett:
  config: /etc/barrett/wam7w.conf  # libbarrett's 7-DOF WAM (wrist) configuration
  bus: can0
  dof: 7
  wait_for_shift_activate: true
  link: auto
