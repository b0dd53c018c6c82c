<!--
  spatial7_mounted.xml (basereact, MuJoCo 2.2.2)

  Arm: Spatial seven-joint arm: a 3-DOF shoulder (yaw j1 about z, pitch j2 about y, roll j3
  about x = along link1, applied in that order), a 1-DOF elbow (pitch j4 about y) and a
  3-DOF wrist (pitch j5 about y, yaw j6 about z, roll j7 about x = along the hand) on two
  standard links and a hand link: paper example 6 (Sec. V.B) with a
  seven-degree-of-freedom (one redundant joint for a 6-D end-effector task) manipulator.

  Parameters (paper's values; SI units, radians):
    body   kind      L [m]  M [kg]  COM in link [m]  (Ixx, Iyy, Izz) about COM [kg m^2]
    link1  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
    link2  standard  1      1       (0.5, 0, 0)      (0.001, 0.75, 0.75)
    link3  hand      0.25   2       (0.125, 0, 0)    (0.001, 0.281, 0.281)
  Ixx: the paper gives Ixx = 0 (ideal slender rod), which MuJoCo rejects (zero principal
  inertia). Every link uses Ixx = 0.001 kg m^2 instead, i.e. a rod of about 4.5 cm radius
  (m r^2 / 2 = 0.001 for the 1 kg links). It does matter in this spatial arm (roll about a
  link's own axis), hence the armature below.

  Armature: the roll joints j3 and j7 turn the links about their own long axes. With the
  arm straight (qpos0) everything they move lies on that axis, so the joint-space inertia
  seen by j3 is 3 x 0.001 kg m^2 and by j7 0.001 kg m^2: near zero, which makes the
  dynamics stiff. Both get armature="0.01" kg m^2; every other joint has armature 0.
  Armature enters only the joint-space inertia matrix qM; it is not part of body_mass /
  body_inertia, so it is not in cinert / cfrc_int and the mount sensors never see it
  directly (only through the accelerations a given joint torque produces).

  Base: MOUNTED. 'base' has no joint (welded to the world) and an explicit zero
  inertial (without one, MuJoCo 2.2.2 sets a mass-less body's body_ipos to its body pos,
  which is harmless but confusing). The 'mount' site is on 'base' at joint 1's origin,
  so the mount sensors read the wrench that the world exerts on base + arm through the
  weld (cfrc_int of base, in the site frame = base frame), i.e. the arm's base reaction.
  Joint 1 sits at the world origin. The base is not rotated.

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
<mujoco model="spatial7_mounted">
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
    <!-- cameras framing the whole reach (2.25 m) around joint 1, 45 deg field of view:
         "iso" an oblique view, "top" from above, "front" from +x -->
    <camera name="iso" pos="5.017 -2.634 3.251" quat="0.72 0.44 0.24 0.48" fovy="45"/>
    <camera name="top" pos="0 0 6.533" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="front" pos="6.533 0 0" quat="0.5 0.5 0.5 0.5" fovy="45"/>
    <geom name="floor" type="plane" size="6 6 0.1" pos="0 0 -2.5" material="grid"
          contype="0" conaffinity="0"/>
    <body name="base" pos="0 0 0">
      <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
      <geom name="base_box" type="box" size="0.12 0.12 0.08" rgba="0.5 0.5 0.55 1"
            contype="0" conaffinity="0"/>
      <site name="mount" pos="0 0 0" size="0.03"/>
      <body name="link1" pos="0 0 0">
        <joint name="j1" type="hinge" pos="0 0 0" axis="0 0 1"/>
        <joint name="j2" type="hinge" pos="0 0 0" axis="0 1 0"/>
        <joint name="j3" type="hinge" pos="0 0 0" axis="1 0 0" armature="0.01"/>
        <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
        <geom name="link1_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
              rgba="0.85 0.33 0.10 1" contype="0" conaffinity="0"/>
        <body name="link2" pos="1 0 0">
          <joint name="j4" type="hinge" pos="0 0 0" axis="0 1 0"/>
          <inertial pos="0.5 0 0" mass="1" diaginertia="0.001 0.75 0.75"/>
          <geom name="link2_geom" type="capsule" fromto="0 0 0 1 0 0" size="0.035"
                rgba="0.93 0.69 0.13 1" contype="0" conaffinity="0"/>
          <body name="link3" pos="1 0 0">
            <joint name="j5" type="hinge" pos="0 0 0" axis="0 1 0"/>
            <joint name="j6" type="hinge" pos="0 0 0" axis="0 0 1"/>
            <joint name="j7" type="hinge" pos="0 0 0" axis="1 0 0" armature="0.01"/>
            <inertial pos="0.125 0 0" mass="2" diaginertia="0.001 0.281 0.281"/>
            <geom name="link3_geom" type="capsule" fromto="0 0 0 0.25 0 0" size="0.05"
                  rgba="0.47 0.67 0.19 1" contype="0" conaffinity="0"/>
            <site name="ee" pos="0.25 0 0" size="0.025" rgba="1 0.2 0.2 1"/>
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
    <motor name="m5" joint="j5" gear="1"/>
    <motor name="m6" joint="j6" gear="1"/>
    <motor name="m7" joint="j7" gear="1"/>
  </actuator>

  <sensor>
    <force name="mount_force" site="mount"/>
    <torque name="mount_torque" site="mount"/>
  </sensor>
</mujoco>
