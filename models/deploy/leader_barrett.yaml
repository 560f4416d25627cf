# The leader on the lab's 4-DOF WAM (s4c-arm-barrett, docs/libbarrett.md): the controller block
# of leader_free_motion.yaml, over the lab network to the follower's PC (follower_barrett.yaml).
# The operator moves the leader; nothing is simulated.
#   leader PC:   build/bin/s4c-arm-barrett --deployment models/deploy/leader_barrett.yaml
role: leader
arm: ../wam/leader.yaml            # parameters default to ../ident/leader_coulomb.yaml
controller:
  architecture: 4c-DC
  force_gain: 0.5                  # Cf (Table II)
  estimator: {kind: inverse_dynamics, acceleration_scale: 0.25}
  link_policy:
    sync_pose: [0.0, 0.8, 0.0, 1.6]   # both arms move here along their quintics, then link
    relink: auto
link:
  local: 10.0.0.1:15001            # the leader PC's address on the arms' network
  peer: 10.0.0.2:15002             # the follower PC's
realtime:
  period: 0.002                    # libbarrett's execution manager's; it runs the loop on its own real-time thread
duration: 0                        # until SIGINT / SIGTERM, Shift-idle or E-stop
log: ../../results/deploy/leader_barrett
backend: barrett
barrett:
  config: /etc/barrett/wam4.conf   # libbarrett's 4-DOF WAM configuration, as installed on the PC
  bus: can0
  dof: 4
  wait_for_shift_activate: true
  link: auto                       # relink: auto links by itself; key or start with relink: request
