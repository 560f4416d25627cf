<!-- Lockstep scene of the bilateral pair: the leader (left, orange) and the follower (right,
     blue) side by side, 1.6 m apart. The arms' bodies come from their URDFs: the simulator
     generates leader_arm.xml and follower_arm.xml (see sim/mjcf_from_urdf.h). -->
<mujoco model="s4c_teleop">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="0.0005" integrator="Euler" gravity="0 0 -9.81"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.72 0.72 0.70"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.55 0.65 0.75" rgb2="0.15 0.18 0.22"
             width="256" height="256"/>
  </asset>
  <worldbody>
    <light name="key" pos="0 -2 3.5" dir="0 0.5 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <light name="fill" pos="0 2 3" dir="0 -0.5 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="floor" type="plane" size="6 6 0.1" material="floor" contype="1" conaffinity="2"/>
    <camera name="overview" pos="0 -3.4 1.6" xyaxes="1 0 0 0 0.35 0.94" fovy="45"/>
    <camera name="leader_closeup" pos="-0.8 -1.6 1.2" xyaxes="1 0 0 0 0.4 0.92" fovy="45"/>
    <camera name="follower_closeup" pos="0.8 -1.6 1.2" xyaxes="1 0 0 0 0.4 0.92" fovy="45"/>
    <body name="leader_mount" pos="-0.8 0 0">
      <include file="leader_arm.xml"/>
    </body>
    <body name="follower_mount" pos="0.8 0 0">
      <include file="follower_arm.xml"/>
    </body>
  </worldbody>
</mujoco>
