<?xml version="1.0"?>
<!--
  3-PRS parallel manipulator: three vertical actuated prismatic joints on the
  base at 120 degrees, each followed by a revolute joint tangent to the base
  circle, a fixed-length leg and a spherical joint at a platform vertex.
  See README.md in this folder.

  Geometry at q = 0 (all tree joints at zero), world frame = base frame:
    limb i (i = 1, 2, 3) at azimuth th_i = 2 pi (i - 1) / 3, radial u_i,
    tangent t_i = z x u_i;
    slider column    through B_i = rb u_i, vertical (P joint, axis z)
    R joint          at B_i (slider height 0), axis t_i
    platform vertex  A_i = rp u_i + h z           (S joint centre)
    platform centre  C   = h z, platform parallel to the base (not rotated).
  The leg B_i -> A_i (length l = sqrt((rb - rp)^2 + h^2)) lies in the
  vertical plane of u_i, perpendicular to the R axis t_i.

  Frames: the slider frame is turned by yaw th_i (local x = u_i, local
  y = t_i, local z = z); the leg frame is further tilted about local y by
  leg_tilt, so that local y = R axis t_i and local z = the leg B_i -> A_i.
  Limb 1 (th_1 = 0) carries the platform in the tree through its spherical
  joint S1 and the fixed joint platform_mount; limbs 2 and 3 end at the top
  of their legs and meet the platform through spherical loop joints S2 and
  S3, which are closed exactly at q = 0.
-->
<robot name="3prs" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) -->
  <xacro:arg name="rb" default="0.3"/>   <!-- radius of the circle of slider columns -->
  <xacro:arg name="rp" default="0.15"/>  <!-- platform circumradius -->
  <xacro:arg name="h" default="0.2"/>    <!-- platform height above the R joints at q = 0 -->

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="h" value="$(arg h)"/>

  <!-- leg length, and leg tilt from the vertical (about local y) -->
  <xacro:property name="leg_len" value="${sqrt((rb - rp)**2 + h**2)}"/>
  <xacro:property name="leg_tilt" value="${atan2(rp - rb, h)}"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- One P-R leg; the S joint is added per limb below. -->
  <xacro:macro name="pr_leg" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:body name="slider${i}"/>
    <xacro:body name="leg${i}"/>
    <!-- P: vertical column through B_i (local z = world z) -->
    <xacro:prismatic_joint name="P${i}" parent="base" child="slider${i}"
                           xyz="${rb*cos(th)} ${rb*sin(th)} 0"
                           rpy="0 0 ${th}" axis="0 0 1"/>
    <!-- R: on the slider, axis tangent to the base circle (local y) -->
    <xacro:revolute_joint name="R${i}" parent="slider${i}" child="leg${i}"
                          rpy="0 ${leg_tilt} 0" axis="0 1 0"/>
  </xacro:macro>

  <!-- Limb 1: P1 - R1 - S1 (in the tree) - platform -->
  <xacro:pr_leg i="1"/>
  <xacro:body name="leg1_tip"/>
  <xacro:spherical_joint name="S1" parent="leg1" child="leg1_tip"
                         xyz="0 0 ${leg_len}"/>
  <!-- leg1_tip sits at A_1 with the leg-1 orientation Ry(leg_tilt); the mount
       puts the platform frame at C, parallel to the base frame. -->
  <xacro:fixed_joint name="platform_mount" parent="leg1_tip" child="platform"
                     xyz="${-rp*cos(leg_tilt)} 0 ${-rp*sin(leg_tilt)}"
                     rpy="0 ${-leg_tilt} 0"/>

  <!-- Limbs 2, 3: P - R in the tree, S as a loop joint -->
  <xacro:macro name="prs_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:pr_leg i="${i}"/>
    <loop_joint name="S${i}" type="spherical">
      <link1 link="leg${i}" xyz="0 0 ${leg_len}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0"
             rpy="0 ${leg_tilt} ${th}"/>
    </loop_joint>
  </xacro:macro>
  <xacro:prs_loop_limb i="2"/>
  <xacro:prs_loop_limb i="3"/>

  <!-- Actuators: the three vertical sliders -->
  <actuator joint="P1"/>
  <actuator joint="P2"/>
  <actuator joint="P3"/>
</robot>
