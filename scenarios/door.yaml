# Door opening (the paper's Section IV-F): the operator model pulls the leader's handle along
# the plan below. The follower presses the lever handle until the latch releases, pushes the
# door open with its end effector, then slides the end effector past the door's free edge into
# the doorway, so that the closer swings the door onto the forearm; sweeping the arm forward,
# the forearm pushes the door open again.
name: door
scene: scenes/door.yaml  # door.xml: panel, hinge, closer, lever handle (dimensions there)
duration: 24.0           # s
start: [-0.3, -0.74, 0.0, 2.61]  # both arms; finger tips 0.15 m in front of the door, below the handle
controllers: [2c-GC, 2c-DC, 4c-GC, 4c-DC, 2c-GC-FF, 2c-GC-LFB]
controller:                # both arm sides (`leader:` / `follower:` inside override one side)
  force_gain: 0.5          # Cf (Table II)
  # implementation: paper  # default: the paper's text; group: the group's code (docs/configuration.md)
  # feedforward_at: other  # eq. 26 (the implementation's choice; "own" = the group's code)
  estimator:
    kind: inverse_dynamics   # or momentum_observer
    acceleration_scale: 0.25 # alpha
    # output_low_pass: 180.0 # rad/s, output low-pass of the estimates (the implementation's choice)
link:                      # in-process link between the sides (lockstep)
  delay_cycles: 0          # one-way delay [2 ms cycles]
  jitter_cycles: 0         # extra delay, uniform 0..jitter [cycles]
  loss: 0.0                # probability that a message is lost
door:
  release_angle: 0.45    # rad of handle travel that retracts the latch bolt
  play: 0.005            # rad the engaged bolt lets the door move
  open_angle: 0.35       # rad (20 deg): "open"
  contact_threshold: 1.0 # N, a link touches above this normal force
operator:                # the hand (sim/door_hand.h); values are assumptions from the literature cited
  stiffness: 600.0       # N/m, arm endpoint stiffness stiffened for manipulation (Burdet et al. 2001,
                         # Nature 414: a few hundred to ~1000; ~300 relaxed: Mussa-Ivaldi et al. 1985)
  damping: 30.0          # N s/m (Tsuji et al. 1995, Biol Cybern 72: of order 5-50 across postures)
  mass: 1.0              # kg riding on the tool: the hand (0.6 % of body mass, 0.45 kg at 75 kg) and about
                         # half the forearm (1.6 %, 1.2 kg) after Dempster's segment table as given by
                         # Winter, Biomechanics and Motor Control of Human Movement; range 0.45-1.65
  weight_supported: true # the operator's posture carries the hand's weight; only its inertia loads the tool
  rotational_stiffness: 2.0  # N m/rad, wrist about the grasp: passive wrist ~1 (Formica et al. 2012,
                             # J Neurophysiol 108), several times more with a firm grip; range 1-10
  rotational_damping: 0.05   # N m s/rad, wrist damping of order 0.02-0.05 (Charles & Hogan 2011, J Biomech 44)
  hand_link: wam_tool    # leader link the hand holds
  tool_link: wam_tool_tip  # follower link the waypoints place: the hand's finger tips
  # Positions of the follower's tool (the hand's finger tips, 0.20 m beyond the flange) in the
  # scene's world frame [m] (the handle's lever runs from (1.095, -0.28, 0.75) to
  # (1.095, -0.15, 0.75)); time to get there, then hold [s]. through and sweep put the tips
  # 0.20 m along the forearm beyond where the bare flange went, so that the arm takes the same
  # pose and the door still closes onto the forearm rather than the hand.
  waypoints:
    - {name: approach,  position: [1.03, -0.20, 0.86], time: 3.0, hold: 0.5}
    - {name: grasp,     position: [1.085, -0.20, 0.79], time: 2.0, hold: 0.5}
    - {name: turn,      position: [1.085, -0.20, 0.66], time: 2.0, hold: 0.5}
    - {name: push,      position: [1.25, -0.18, 0.62], time: 2.0, hold: 0.0}
    - {name: lower,     position: [1.30, -0.16, 0.50], time: 1.5, hold: 0.0}
    - {name: push_wide, position: [1.55, -0.12, 0.50], time: 2.5, hold: 0.5}
    - {name: through,   position: [1.68, -0.59, 0.44], time: 3.0, hold: 1.0}
    - {name: sweep,     position: [1.78, -0.46, 0.46], time: 3.0, hold: 2.0}
render:                  # cameras: door, door_far_side, door_top, door_handle, door_contact (models/scenes/door.xml)
  camera: door           # the video, and key frames of events not listed under key_frames
  also: [door_far_side]  # more cameras for those key frames
  key_frames:            # cameras per event, the first one's file <controller>_<event>.png
    approach: [door_handle, door]  # the tool reaching the lever (the far side's view is the door's back)
    handle: [door_handle, door]    # the lever pressed, the latch released
    contact: [door_contact, door_top]  # the closing panel on the forearm (the door camera's jamb hides it)
    open: [door, door_top]
    end: [door, door_far_side]
  width: 640
  height: 480
  fps: 25
  overlay: true          # time, hand-plan phase and controller written on each frame
  reflections: false     # the floor's faint mirror image: a second scene pass, a quarter of a frame's time
  shadow_size: 1024      # px of the shadow map (0: the scene's 2048; no visible difference)
  video_shadows: false   # shadows cost ~40 % of a video frame; the key frames keep them
sweep:                   # s4c door-sweep: the operator grid and the force-feedback gains searched
  stiffness: [300.0, 650.0, 1000.0]  # N/m, the range of operator.stiffness above
  damping: [5.0, 27.5, 50.0]         # N s/m
  mass: [0.0, 1.0, 2.0]              # kg
  gains: [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0]  # Cf (4c) or K (FF, LFB)
  controllers: [2c-GC, 4c-GC, 4c-DC] # the four-channel controllers and the two-channel baseline
