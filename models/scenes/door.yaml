# The bilateral pair with the door in front of the follower (the door-opening case study).
mjcf: door.xml
plant: teleop_plant.yaml
control_period: 0.002   # s (500 Hz, as the WAMs)
timestep: 0.0005        # s, physics substep; 4 per control period
seed: 1
arms:
  - name: leader
    arm: ../wam/leader.yaml
    include: leader_arm.xml
  - name: follower
    arm: ../wam/follower.yaml
    include: follower_arm.xml
