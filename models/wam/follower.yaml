# Follower: 7-DOF WAM; the paper controls J1-J4 and holds the wrist (J5-J7) rigid.
urdf: follower.urdf
base_link: wam_base
tip_link: wam_tool         # wrist flange (frame 7)
controlled_joints: [wam_j1, wam_j2, wam_j3, wam_j4]
locked_joints: {wam_j5: 0.0, wam_j6: 0.0, wam_j7: 0.0}
home: [0.0, -2.0, 0.0, 3.13]
