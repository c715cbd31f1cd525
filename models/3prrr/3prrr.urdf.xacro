<?xml version="1.0"?>
<!--
  Cartesian 3-PRRR translational parallel manipulator (Kim and Tsai's
  Cartesian parallel manipulator; Kong and Gosselin's 3-PRRR family).
  See README.md in this folder.

  Limb i (i = 1, 2, 3) has the right-handed triad (e_i, f_i, g_i), a cyclic
  permutation of the base axes:
    limb 1: e = x, f = y, g = z
    limb 2: e = y, f = z, g = x
    limb 3: e = z, f = x, g = y
  Its actuated prismatic joint slides along e_i and its three revolute axes
  are parallel to e_i, so the R-R-R chain is planar in a plane normal to e_i.

  Geometry at q = 0, world frame = base frame, platform centre at the origin:
    platform-side R axis   C_i = -r e_i
    elbow R axis           B_i = C_i - l2 f_i      (distal link B_i -> C_i along f_i)
    slider-side R axis     A_i = B_i - l1 g_i      (proximal link A_i -> B_i along g_i)
  so the two links of every limb meet at 90 degrees (far from the stretched
  and folded limb singularities).  The rail of limb i is the line through A_i
  with direction e_i; the slider frame is at A_i at q = 0.

  All link frames are parallel to the base frame at q = 0 (joint origins
  carry translations only; the axes are given as vectors).  Limb 1 carries the
  platform in the tree (R1_platform, then the fixed joint platform_mount);
  limbs 2 and 3 meet the platform through revolute loop joints R2_platform,
  R3_platform (axis e_i), closed exactly at q = 0.
-->
<robot name="3prrr" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) -->
  <xacro:arg name="l1" default="0.15"/>  <!-- proximal link A_i -> B_i -->
  <xacro:arg name="l2" default="0.3"/>   <!-- distal link B_i -> C_i -->
  <xacro:arg name="r" default="0.1"/>    <!-- platform centre -> platform R axis -->

  <xacro:property name="l1" value="$(arg l1)"/>
  <xacro:property name="l2" value="$(arg l2)"/>
  <xacro:property name="r" value="$(arg r)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i up to its distal link: P along e, R at A, R at B (axes e). -->
  <xacro:macro name="prr_leg" params="i ex ey ez fx fy fz gx gy gz">
    <xacro:body name="slider${i}"/>
    <xacro:body name="proximal${i}"/>
    <xacro:body name="distal${i}"/>
    <!-- A_i = -r e - l2 f - l1 g -->
    <xacro:prismatic_joint name="P${i}" parent="base" child="slider${i}"
                           xyz="${-r*ex - l2*fx - l1*gx} ${-r*ey - l2*fy - l1*gy} ${-r*ez - l2*fz - l1*gz}"
                           axis="${ex} ${ey} ${ez}"/>
    <xacro:revolute_joint name="R${i}_slider" parent="slider${i}" child="proximal${i}"
                          axis="${ex} ${ey} ${ez}"/>
    <!-- B_i - A_i = l1 g -->
    <xacro:revolute_joint name="R${i}_elbow" parent="proximal${i}" child="distal${i}"
                          xyz="${l1*gx} ${l1*gy} ${l1*gz}" axis="${ex} ${ey} ${ez}"/>
  </xacro:macro>

  <!-- Limb 1 (e = x, f = y, g = z) carries the platform -->
  <xacro:prr_leg i="1" ex="1" ey="0" ez="0" fx="0" fy="1" fz="0" gx="0" gy="0" gz="1"/>
  <xacro:body name="tip1"/>
  <!-- C_1 - B_1 = l2 y -->
  <xacro:revolute_joint name="R1_platform" parent="distal1" child="tip1"
                        xyz="0 ${l2} 0" axis="1 0 0"/>
  <!-- tip1 sits at C_1 = -r x; the platform centre is at the origin -->
  <xacro:fixed_joint name="platform_mount" parent="tip1" child="platform"
                     xyz="${r} 0 0"/>

  <!-- Limbs 2, 3: the platform-side R is a revolute loop joint -->
  <xacro:macro name="prrr_loop_limb" params="i ex ey ez fx fy fz gx gy gz">
    <xacro:prr_leg i="${i}" ex="${ex}" ey="${ey}" ez="${ez}"
                   fx="${fx}" fy="${fy}" fz="${fz}" gx="${gx}" gy="${gy}" gz="${gz}"/>
    <loop_joint name="R${i}_platform" type="revolute">
      <link1 link="distal${i}" xyz="${l2*fx} ${l2*fy} ${l2*fz}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${-r*ex} ${-r*ey} ${-r*ez}" rpy="0 0 0"/>
      <axis xyz="${ex} ${ey} ${ez}"/>
    </loop_joint>
  </xacro:macro>
  <xacro:prrr_loop_limb i="2" ex="0" ey="1" ez="0" fx="0" fy="0" fz="1" gx="1" gy="0" gz="0"/>
  <xacro:prrr_loop_limb i="3" ex="0" ey="0" ez="1" fx="1" fy="0" fz="0" gx="0" gy="1" gz="0"/>

  <!-- Actuators: the three prismatic joints (along x, y, z) -->
  <actuator joint="P1"/>
  <actuator joint="P2"/>
  <actuator joint="P3"/>
</robot>
