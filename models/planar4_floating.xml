<!--
  planar4_floating.xml (basereact, MuJoCo 2.2.2)

  Arm: Planar four-link arm (4 revolute joints, relative angles, motion in the world xy
  plane): paper examples 2 (joint 1 locked) and 3 with a four-link manipulator (two
  redundant joints for a 2-D end-point path).

  Parameters (paper's values; SI units, radians):
    body   kind      L [m]  M [kg]  COM in link [m]  (Ixx, Iyy, Izz) about COM [kg m^2]
    link1  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
    link2  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
    link3  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
    link4  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
  Ixx: the paper gives Ixx = 0 (ideal slender rod), which MuJoCo rejects (zero principal
  inertia). Every link uses Ixx = 0.001 kg m^2 instead, i.e. a rod of about 4.5 cm radius
  (m r^2 / 2 = 0.001 for the 1 kg links). Irrelevant here: the links only rotate about z,
  a principal axis of every link, so Ixx never enters the planar dynamics or the
  mount readings (tests/models_test.cc checks this).

  Base: FLOATING. 'base' is a free body (freejoint 'base_free', joint 0), a uniform 1 m
  cube of 100 kg with its centre at joint 1: I = m (a^2 + a^2) / 12 = 16.6667 kg m^2
  about each axis. A force/torque sensor on a free-joint body would read ~0 (nothing
  holds it), so the 'mount' site is on link1 at joint 1's origin: the mount sensors read
  the wrench transmitted between the base and the arm (cfrc_int of link1, in the
  site frame = link1 frame).
  Joint 1 sits at world (1, 1, 0), so world x, y are the paper's path coordinates
  (in which joint 1 is at (1, 1)). The base is not rotated.

  Conventions (relied on by the rest of the code): bodies base, link1, link2, ...; each link
  frame has its origin at the joint(s) that move it and the link lies along its local +x
  axis; a child link's origin is at (L, 0, 0) of its parent. Hinges j1, j2, ... in chain
  order, unlimited, undamped; joint angles are relative to the previous link. One motor
  m<i> (gear 1, no ctrl limits) per hinge. Site 'ee' at the tip of the last link. Sensors
  mount_force / mount_torque on site 'mount'. No gravity, timestep 1 ms, RK4.
  inertiafromgeom="false": the geoms are visual only (contype = conaffinity = 0 on every
  geom, no contacts at all) and carry no mass. The default geom mass="0" is redundant with
  inertiafromgeom="false" but keeps the model identical after mj_saveLastXML, which in
  MuJoCo 2.2.2 drops inertiafromgeom="false" (the mounted base would otherwise get the box's
  mass on reload).
-->
<mujoco model="planar4_floating">
  <compiler angle="radian" autolimits="true" inertiafromgeom="false"/>
  <option timestep="0.001" gravity="0 0 0" integrator="RK4"/>

  <visual>
    <global offwidth="1280" offheight="720"/>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.6 0.6 0.6" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.15 0.2 0.25" rgb2="0.2 0.25 0.3" mark="edge" markrgb="0.3 0.35 0.4"/>
    <material name="grid" texture="grid" texrepeat="1 1" texuniform="true"/>
  </asset>

  <default>
    <geom contype="0" conaffinity="0" mass="0"/>
    <joint type="hinge" limited="false" damping="0" armature="0"/>
    <site rgba="1 1 1 1"/>
  </default>

  <worldbody>
    <!-- cameras: "top" looks down on the arm's plane (as in the paper's figures) and frames
         its whole reach (4 m) around joint 1, at 45 deg field of view; "oblique" sees the
         same from 57.5 deg above the plane, for what lies below it (base devices) -->
    <camera name="top" pos="1 1 10.26" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="oblique" pos="1 -4.516 8.651" quat="0.96 0.28 0 0" fovy="45"/>
    <geom name="floor" type="plane" size="6 6 0.1" pos="1 1 -0.6" material="grid"
          contype="0" conaffinity="0"/>
    <body name="base" pos="1 1 0">
      <freejoint name="base_free"/>
      <inertial pos="0 0 0" mass="100" diaginertia="16.6667 16.6667 16.6667"/>
      <geom name="base_box" type="box" size="0.5 0.5 0.5" rgba="0.6 0.6 0.65 0.25"
            contype="0" conaffinity="0"/>
      <body name="link1" pos="0 0 0">
        <joint name="j1" type="hinge" pos="0 0 0" axis="0 0 1"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
        <geom name="link1_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
              rgba="0.85 0.33 0.10 1" contype="0" conaffinity="0"/>
        <site name="mount" pos="0 0 0" size="0.03"/>
        <body name="link2" pos="1 0 0">
          <joint name="j2" type="hinge" pos="0 0 0" axis="0 0 1"/>
          <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
          <geom name="link2_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
                rgba="0.93 0.69 0.13 1" contype="0" conaffinity="0"/>
          <body name="link3" pos="1 0 0">
            <joint name="j3" type="hinge" pos="0 0 0" axis="0 0 1"/>
            <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
            <geom name="link3_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
                  rgba="0.47 0.67 0.19 1" contype="0" conaffinity="0"/>
            <body name="link4" pos="1 0 0">
              <joint name="j4" type="hinge" pos="0 0 0" axis="0 0 1"/>
              <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
              <geom name="link4_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
                    rgba="0.30 0.75 0.93 1" contype="0" conaffinity="0"/>
              <site name="ee" pos="1 0 0" size="0.025" rgba="1 0.2 0.2 1"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="m1" joint="j1" gear="1"/>
    <motor name="m2" joint="j2" gear="1"/>
    <motor name="m3" joint="j3" gear="1"/>
    <motor name="m4" joint="j4" gear="1"/>
  </actuator>

  <sensor>
    <force name="mount_force" site="mount"/>
    <torque name="mount_torque" site="mount"/>
  </sensor>
</mujoco>
