# Free motion (the project's protocol) at Cf = 0.3, below the sim's four-channel stability
# boundary in free motion (0.46 for 4c-GC and 4c-DC by `s4c stability --sim-boundary 6`; at the
# paper's Cf = 0.5 both run away, docs/stability.md). On the experiments' arms 4c-DC still
# faults in 1 of 6 trials of `s4c evaluate scenarios/free_motion_cf0.3.yaml` (magnitude 1: the
# leader's J4 velocity guard at 5.3 s, reached by the commanded motion with the arms together,
# not a runaway; 60 s and 300 s trials fault in that trial only: docs/stability.md, "Long runs").
# The controller ordering test runs on this file; s4c reproduce does not.
# Only the force gain differs from the base; the rest of its `controller:` block stays.
base: free_motion.yaml
name: free_motion_cf0.3
controller:
  force_gain: 0.3
