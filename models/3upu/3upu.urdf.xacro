<?xml version="1.0"?>
<!--
  4-DOF (3T1R) 3-UPU parallel manipulator (Zhao, Li, Yang, Yu, Robotica 27
  (2009), Example 5).  See README.md in this folder.

  Geometry at q = 0, world frame = base frame:
    limb i (i = 1, 2, 3) at azimuth th_i = 2 pi (i - 1) / 3; radial u_i,
    tangent t_i = z x u_i;
    base U centre     B_i = rb u_i
    platform U centre A_i = rp u_i + h z
    platform centre   C   = h z, platform parallel to the base.
  Universal joints of limb i, in the order of the chain base -> platform:
    base U      Ub_i: first axis z (perpendicular to the base), second t_i
    platform U  Up_i: first axis t_i,  second axis z
  so both universal-joint planes of the limb are the plane spanned by t_i and
  z: parallel to each other and perpendicular to the base, as in Example 5.
  The limb constraint is then a couple along u_i (normal to the U planes);
  the three couples are horizontal, so the platform has 3T + 1R about z.
  The P axis is the leg direction B_i -> A_i (in the u_i-z plane), which is
  not in the U planes provided rp != rb.

  Leg frames carry the yaw th_i (local x = u_i, y = t_i, z = z); no further
  rotation, so the P axis is the unit vector (rp - rb, 0, h) / leg_len.
  Limb 1 (th_1 = 0) carries the platform (Up1 in the tree, then the fixed
  joint platform_mount); limbs 2 and 3 meet the platform through universal
  loop joints Up2, Up3 (axis = t_i in the leg frame, axis2 = z in the
  platform frame), closed exactly at q = 0.
-->
<robot name="3upu" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m); rp must differ from rb -->
  <xacro:arg name="rb" default="0.3"/>   <!-- base circumradius -->
  <xacro:arg name="rp" default="0.15"/>  <!-- platform circumradius -->
  <xacro:arg name="h" default="0.3"/>    <!-- platform height at q = 0 -->

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="h" value="$(arg h)"/>

  <!-- leg vector B_i -> A_i in the leg frame, its length and unit vector -->
  <xacro:property name="leg_len" value="${sqrt((rp - rb)**2 + h**2)}"/>
  <xacro:property name="leg_ux" value="${(rp - rb)/leg_len}"/>
  <xacro:property name="leg_uz" value="${h/leg_len}"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- One U-P leg; the platform U is added per limb below. -->
  <xacro:macro name="up_leg" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:body name="leg${i}_lower"/>
    <xacro:body name="leg${i}_upper"/>
    <!-- base U: axes z (vertical) then t_i (local y) -->
    <xacro:universal_joint name="Ub${i}" parent="base" child="leg${i}_lower"
                           xyz="${rb*cos(th)} ${rb*sin(th)} 0" rpy="0 0 ${th}"
                           axis1="0 0 1" axis2="0 1 0"/>
    <!-- P along the leg; leg${i}_upper starts at B_i at q = 0 -->
    <xacro:prismatic_joint name="P${i}" parent="leg${i}_lower" child="leg${i}_upper"
                           axis="${leg_ux} 0 ${leg_uz}"/>
  </xacro:macro>

  <!-- Limb 1: Ub1 - P1 - Up1 (in the tree) - platform -->
  <xacro:up_leg i="1"/>
  <xacro:body name="leg1_tip"/>
  <!-- platform U: axes t_1 (local y) then z -->
  <xacro:universal_joint name="Up1" parent="leg1_upper" child="leg1_tip"
                         xyz="${rp - rb} 0 ${h}" axis1="0 1 0" axis2="0 0 1"/>
  <!-- leg1_tip sits at A_1, parallel to the base frame (th_1 = 0) -->
  <xacro:fixed_joint name="platform_mount" parent="leg1_tip" child="platform"
                     xyz="${-rp} 0 0"/>

  <!-- Limbs 2, 3: Ub - P in the tree, Up as a universal loop joint -->
  <xacro:macro name="upu_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:up_leg i="${i}"/>
    <loop_joint name="Up${i}" type="universal">
      <link1 link="leg${i}_upper" xyz="${rp - rb} 0 ${h}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0" rpy="0 0 ${th}"/>
      <axis xyz="0 1 0"/>   <!-- t_i, in the leg${i}_upper frame -->
      <axis2 xyz="0 0 1"/>  <!-- z, in the platform frame -->
    </loop_joint>
  </xacro:macro>
  <xacro:upu_loop_limb i="2"/>
  <xacro:upu_loop_limb i="3"/>

  <!-- Actuators: the three prismatic legs (underactuated: 3 inputs, 4 DOF) -->
  <actuator joint="P1"/>
  <actuator joint="P2"/>
  <actuator joint="P3"/>
</robot>
