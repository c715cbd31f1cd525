<?xml version="1.0"?>
<!--
  Planar five-bar linkage (2-DOF RRRRR parallel manipulator), the two base
  joints actuated.  See README.md in this folder.

  Everything lies in the plane z = 0 and every joint axis is z.
    base pivots     A_1 = (-base/2, 0), A_2 = (base/2, 0)     (actuated)
    end-effector    P = (x, y), the joint between the two distal links
    elbows          B_i: |B_i - A_i| = l1 (proximal link i),
                    |P - B_i| = l2 (distal link i); of the two assembly
                    modes, elbow = +1 puts B_i to the left of A_i -> P,
                    elbow = -1 to the right.  The defaults (elbow1 = +1,
                    elbow2 = -1) put both elbows outside ("elbows out").
  The platform is distal link 1: the link distal1 and, rigidly attached to
  it by the fixed joint platform_mount, the link platform, whose frame is at
  the end-effector point P, parallel to the base frame at q = 0.
  All link frames are parallel to the base frame (joint origins carry
  translations only); each link frame sits at its proximal joint.
  Limb 1 (proximal1) carries the platform in the tree; limb 2 (proximal2,
  distal2) meets it at P through the revolute loop joint R2_platform, closed
  exactly at q = 0.
  Spatial Grubler-Kutzbach gives 6 (5 - 1 - 5) + 5 = -1; the true mobility
  is 2 (planar: 3 (5 - 1 - 5) + 5 = 2).
-->
<robot name="fivebar" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) and end-effector position at q = 0 (m) -->
  <xacro:arg name="base" default="0.2"/>   <!-- distance A_1 A_2 -->
  <xacro:arg name="l1" default="0.2"/>     <!-- proximal links A_i -> B_i -->
  <xacro:arg name="l2" default="0.25"/>    <!-- distal links B_i -> P -->
  <xacro:arg name="x" default="0.03"/>
  <xacro:arg name="y" default="0.3"/>
  <xacro:arg name="elbow1" default="1"/>   <!-- assembly mode of limb 1, +1 or -1 -->
  <xacro:arg name="elbow2" default="-1"/>  <!-- assembly mode of limb 2, +1 or -1 -->

  <xacro:property name="half" value="${0.5*$(arg base)}"/>
  <xacro:property name="l1" value="$(arg l1)"/>
  <xacro:property name="l2" value="$(arg l2)"/>
  <xacro:property name="px" value="$(arg x)"/>
  <xacro:property name="py" value="$(arg y)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i: base R at A_i and elbow R at B_i (circle intersection of
       (A_i, l1) and (P, l2)).  Defines (scope parent) the offset from the
       elbow to P, dist_x/dist_y, for use by the caller. -->
  <xacro:macro name="rr_leg" params="i ax elbow">
    <xacro:property name="Dx" value="${px - ax}"/>
    <xacro:property name="Dy" value="${py}"/>
    <xacro:property name="D" value="${sqrt(Dx**2 + Dy**2)}"/>
    <xacro:property name="a" value="${(l1**2 - l2**2 + D**2)/(2*D)}"/>
    <xacro:property name="hh" value="${sqrt(l1**2 - a**2)}"/>
    <xacro:property name="ex" value="${ax + (a*Dx - elbow*hh*Dy)/D}"/>
    <xacro:property name="ey" value="${(a*Dy + elbow*hh*Dx)/D}"/>
    <xacro:property name="dist_x" value="${px - ex}" scope="parent"/>
    <xacro:property name="dist_y" value="${py - ey}" scope="parent"/>

    <xacro:body name="proximal${i}"/>
    <xacro:body name="distal${i}"/>
    <xacro:revolute_joint name="R${i}_base" parent="base" child="proximal${i}"
                          xyz="${ax} 0 0" axis="0 0 1"/>
    <xacro:revolute_joint name="R${i}_elbow" parent="proximal${i}" child="distal${i}"
                          xyz="${ex - ax} ${ey} 0" axis="0 0 1"/>
  </xacro:macro>

  <!-- Limb 1 carries the platform: distal1 + platform are one rigid body -->
  <xacro:rr_leg i="1" ax="${-half}" elbow="$(arg elbow1)"/>
  <xacro:fixed_joint name="platform_mount" parent="distal1" child="platform"
                     xyz="${dist_x} ${dist_y} 0"/>

  <!-- Limb 2 closes on the platform at P through a revolute loop joint -->
  <xacro:rr_leg i="2" ax="${half}" elbow="$(arg elbow2)"/>
  <loop_joint name="R2_platform" type="revolute">
    <link1 link="distal2" xyz="${dist_x} ${dist_y} 0" rpy="0 0 0"/>
    <link2 link="platform" xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>

  <!-- Actuators: the two base joints -->
  <actuator joint="R1_base"/>
  <actuator joint="R2_base"/>
</robot>
