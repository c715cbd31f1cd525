<?xml version="1.0"?>
<!--
  Agile Eye: spherical 3-RRR parallel wrist with all pairs of adjacent joint
  axes orthogonal (Gosselin, St-Pierre and Gagne, 1996; the axis labels of
  Bonev, Chablat and Wenger, ICRA 2006).  See README.md in this folder.

  All nine revolute axes pass through the centre O = origin of the base frame.
  At q = 0 (the reference orientation, platform frame = base frame), limb i
  (i = 1, 2, 3) has
    base axis u_i (actuated):   u_1 = x, u_2 = y, u_3 = z
    elbow axis w_i:             w_1 = z, w_2 = x, w_3 = y
    platform axis v_i:          v_1 = y, v_2 = z, v_3 = x
  so u_i . w_i = w_i . v_i = 0 (both link angles 90 deg) and the three platform
  axes are mutually orthogonal; the three base axes are too.  The joint frame
  of an axis a sits at r a (on the axis, at distance r from O); the value of r
  only sets where the frames are drawn, not the kinematics.

  All link frames are parallel to the base frame at q = 0 (joint origins
  carry translations only).  Limb 1 carries the platform in the tree
  (R1_platform, then the fixed joint platform_mount, which puts the platform
  frame at O); limbs 2 and 3 meet the platform through revolute loop joints
  R2_platform, R3_platform (axis v_i), closed exactly at q = 0.
-->
<robot name="agileeye" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Distance (m) from the centre O to the drawn joint frames -->
  <xacro:arg name="r" default="0.1"/>
  <xacro:property name="r" value="$(arg r)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i up to its distal link: R about u (at r u), R about w (at r w). -->
  <xacro:macro name="rr_leg" params="i ux uy uz wx wy wz">
    <xacro:body name="proximal${i}"/>
    <xacro:body name="distal${i}"/>
    <xacro:revolute_joint name="R${i}_base" parent="base" child="proximal${i}"
                          xyz="${r*ux} ${r*uy} ${r*uz}" axis="${ux} ${uy} ${uz}"/>
    <xacro:revolute_joint name="R${i}_elbow" parent="proximal${i}" child="distal${i}"
                          xyz="${r*(wx - ux)} ${r*(wy - uy)} ${r*(wz - uz)}"
                          axis="${wx} ${wy} ${wz}"/>
  </xacro:macro>

  <!-- Limb 1 (u = x, w = z, v = y) carries the platform -->
  <xacro:rr_leg i="1" ux="1" uy="0" uz="0" wx="0" wy="0" wz="1"/>
  <xacro:body name="tip1"/>
  <xacro:revolute_joint name="R1_platform" parent="distal1" child="tip1"
                        xyz="0 ${r} ${-r}" axis="0 1 0"/>
  <!-- tip1 sits at r v_1 = r y; the platform frame is at O -->
  <xacro:fixed_joint name="platform_mount" parent="tip1" child="platform"
                     xyz="0 ${-r} 0"/>

  <!-- Limbs 2, 3: the platform R is a revolute loop joint -->
  <xacro:macro name="rrr_loop_limb" params="i ux uy uz wx wy wz vx vy vz">
    <xacro:rr_leg i="${i}" ux="${ux}" uy="${uy}" uz="${uz}" wx="${wx}" wy="${wy}" wz="${wz}"/>
    <loop_joint name="R${i}_platform" type="revolute">
      <link1 link="distal${i}" xyz="${r*(vx - wx)} ${r*(vy - wy)} ${r*(vz - wz)}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${r*vx} ${r*vy} ${r*vz}" rpy="0 0 0"/>
      <axis xyz="${vx} ${vy} ${vz}"/>
    </loop_joint>
  </xacro:macro>
  <xacro:rrr_loop_limb i="2" ux="0" uy="1" uz="0" wx="1" wy="0" wz="0" vx="0" vy="0" vz="1"/>
  <xacro:rrr_loop_limb i="3" ux="0" uy="0" uz="1" wx="0" wy="1" wz="0" vx="1" vy="0" vz="0"/>

  <!-- Actuators: the three base joints (mutually orthogonal axes) -->
  <actuator joint="R1_base"/>
  <actuator joint="R2_base"/>
  <actuator joint="R3_base"/>
</robot>
