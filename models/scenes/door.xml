<!-- The teleop scene plus the door of the case study (the paper's Section IV-F), in front of
     the follower (whose base is at x = 0.8 m, shoulder 0.346 m above it).

     Door: a 0.85 m x 2.0 m x 0.04 m panel of 12 kg (a hollow-core interior door) on a vertical
     hinge at (1.15, 0.45); it opens away from the follower (positive angle), against a door
     closer: 9 N m at the closed stop (the least of an EN 1154 size-1 closer) rising by 4 N m/rad, 3 N m s/rad damping.
     Lever handle on the follower's side, pivot 0.12 m from the free edge at 0.75 m height (a
     door scaled to the arm's reach), lever 0.13 m long pointing to the hinge, return spring
     1 N m/rad with 0.3 N m preload, travel 0.9 rad.

     Latch: the door hinge's upper limit is held at 0.005 rad (the bolt's play) while the bolt
     is out. The bolt retracts when the handle is pressed past 0.45 rad and catches again only
     once the door is back within the play with the handle released (sim/door.h sets the
     limit each control period). -->
<mujoco model="s4c_door">
  <include file="teleop.xml"/>
  <worldbody>
    <camera name="door" pos="0.0 -1.9 1.7" xyaxes="0.835 -0.550 0.000 0.212 0.322 0.923" fovy="50"/>
    <camera name="door_far_side" pos="2.3 -1.4 1.9" xyaxes="0.757 0.654 0 -0.436 0.505 0.745" fovy="50"/>
    <camera name="door_top" pos="1.25 -0.05 3.6" xyaxes="0 1 0 -1 0 0" fovy="40"/>
    <!-- Key frames of single events (scenarios/door.yaml render.key_frames): the tool at the lever
         handle from the follower's side, low and towards the latch edge, so the arm does not
         hide the lever; the forearm in the doorway from beyond the latch jamb, where the
         closing panel meets it (the door camera sees that behind the jamb). -->
    <camera name="door_handle" pos="0.40 -1.40 1.00" xyaxes="0.902 -0.433 0.000 0.097 0.203 0.974" fovy="50"/>
    <camera name="door_contact" pos="1.55 -1.25 1.05" xyaxes="0.954 0.301 0.000 -0.135 0.428 0.894" fovy="50"/>
    <body name="door_frame" pos="1.15 0 0">
      <!-- Posts on either side of the 0.85 m opening and a header; the jamb on the latch
           side holds the strike. -->
      <geom name="door_post_hinge" type="box" size="0.05 0.04 1.05" pos="0.02 0.49 1.05" rgba="0.55 0.45 0.35 1"
            contype="1" conaffinity="2"/>
      <geom name="door_post_latch" type="box" size="0.05 0.04 1.05" pos="0.02 -0.445 1.05" rgba="0.55 0.45 0.35 1"
            contype="1" conaffinity="2"/>
      <geom name="door_header" type="box" size="0.05 0.51 0.04" pos="0.02 0.02 2.06" rgba="0.55 0.45 0.35 1"
            contype="1" conaffinity="2"/>
      <body name="door_panel" pos="0 0.45 0">
        <joint name="door_hinge" type="hinge" axis="0 0 1" limited="true" range="0 1.7"
               stiffness="4" springref="-2.25" damping="3" armature="0.05"/>
        <inertial pos="0.02 -0.425 1.0" mass="12" diaginertia="4.72 4.0 0.724"/>
        <geom name="door_panel" type="box" size="0.02 0.425 1.0" pos="0.02 -0.425 1.0" rgba="0.85 0.8 0.7 1"
              contype="1" conaffinity="2"/>
        <body name="door_handle" pos="-0.055 -0.73 0.75">
          <joint name="door_handle" type="hinge" axis="-1 0 0" limited="true" range="0 0.9"
                 stiffness="1" springref="-0.3" damping="0.02" armature="0.001"/>
          <inertial pos="0 0.05 0" mass="0.3" diaginertia="0.0006 0.0001 0.0006"/>
          <geom name="door_handle_rose" type="cylinder" size="0.025 0.03" pos="0.03 0 0" quat="0.7071 0 0.7071 0"
                rgba="0.7 0.7 0.72 1" contype="1" conaffinity="2"/>
          <geom name="door_handle_lever" type="capsule" size="0.012" fromto="0 0 0 0 0.13 0"
                rgba="0.7 0.7 0.72 1" contype="1" conaffinity="2" friction="0.6 0.005 0.0001"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
