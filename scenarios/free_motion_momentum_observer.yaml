# Free motion at the paper's Cf = 0.5 with the generalized-momentum observer instead of the
# eq. 23 estimate (docs/teleoperation.md compares the two):
#   s4c evaluate scenarios/free_motion_momentum_observer.yaml
base: free_motion.yaml
name: free_motion_momentum_observer
controller:
  estimator:
    kind: momentum_observer
