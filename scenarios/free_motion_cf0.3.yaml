# Free motion at the largest force gain at which every four-channel trial is stable in the sim.
# At the paper's Cf = 0.5 the simulated four-channel controllers are unstable in free motion
# (free_motion.yaml shows it; docs/teleoperation.md has the mechanism); at 0.4, 4c-DC faults in
# 2 of 6 trials; at 0.3 none does. The controller ordering is checked on this file.
# Only the force gain differs from the base; the rest of its `controller:` block stays.
base: free_motion.yaml
name: free_motion_cf0.3
controller:
  force_gain: 0.3
