# The simulated plant: what the real WAMs have that the controllers' rigid-body models do not.
# Sources: libbarrett wam4.conf / wam7w.conf, Sousa IJRR 2014, the paper's group (docs/models.md).
# One entry per controlled joint (J1-J4).
#
# Friction: tau_f = F_v v + (F_c + (F_s - F_c) exp(-(v/v_s)^2)) sign(v).
#   viscous / coulomb: leader = the 4-DOF arm identified by the paper's group;
#   follower = the 7-DOF WAM of Sousa (J2 also shows a 0.93 N m offset there).
#   stiction: no published breakaway figure for the WAM; assumed 25 % above Coulomb, with a
#   Stribeck velocity of 0.05 rad/s (assumption).
# armature: reflected rotor inertia, derived from libbarrett's drive inertias.
# encoder_resolution: 2 pi / (4096 counts x gear ratio 42, 28.25, 28.25, 18).
# torque_resolution: gear ratio / 2700 counts per N m (puck IPNM).
# torque_limit: 0 = the URDF effort limit (continuous torque).
# torque_noise: std of additive Gaussian torque per 2 ms period (assumption, ~1 command count).
leader:
  armature: [0.205, 0.189, 0.067, 0.035]
  viscous: [2.01, 2.64, 1.63, 0.46]
  coulomb: [2.98, 0.73, 0.62, 0.57]
  stiction: [3.725, 0.9125, 0.775, 0.7125]
  stribeck_velocity: 0.05
  offset: [0.0, 0.0, 0.0, 0.0]
  encoder_resolution: [3.6522e-5, 5.4301e-5, 5.4301e-5, 8.5221e-5]
  torque_resolution: [0.015556, 0.010463, 0.010463, 0.0066667]
  torque_limit: [0, 0, 0, 0]
  torque_noise: [0.016, 0.010, 0.010, 0.007]
  hold_damping: [10.0, 10.0, 5.0, 2.0]
  velocity_cutoff: 180.0
follower:
  armature: [0.205, 0.189, 0.067, 0.035]
  viscous: [1.65, 2.36, 0.81, 0.60]
  coulomb: [1.61, 0.53, 0.37, 0.64]
  stiction: [2.0125, 0.6625, 0.4625, 0.80]
  stribeck_velocity: 0.05
  offset: [0.0, 0.93, 0.0, 0.0]
  encoder_resolution: [3.6522e-5, 5.4301e-5, 5.4301e-5, 8.5221e-5]
  torque_resolution: [0.015556, 0.010463, 0.010463, 0.0066667]
  torque_limit: [0, 0, 0, 0]
  torque_noise: [0.016, 0.010, 0.010, 0.007]
  hold_damping: [10.0, 10.0, 5.0, 2.0]
  velocity_cutoff: 180.0
