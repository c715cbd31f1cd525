<?xml version="1.0"?>
<!--
  6-UPS Gough-Stewart platform.  See README.md in this folder.

  Geometry at q = 0, world frame = base frame:
    legs j = 1..6 grouped in pairs k = (j - 1) // 2, with s = -1 for odd j
    and s = +1 for even j;
    base U centre      B_j = rb (cos b_j, sin b_j, 0),   b_j = 2 pi k/3 + s db
    platform S centre  A_j = (0, 0, h) + rp (cos(p_j + yaw), sin(p_j + yaw), 0),
                                 p_j = 2 pi k/3 + s (pi/3 - dp)
  i.e. the base points are paired around 0, 120, 240 deg and the platform
  points around 60, 180, 300 deg (the classic "6-6" zig-zag layout), each
  base pair feeding two different platform pairs.  The platform frame sits
  at (0, 0, h), rotated by yaw about z.

  Leg frames: the base U joint frame is rotated by rpy = (0, tilt_j, az_j)
  so that its z axis points along the leg B_j -> A_j.  The U axes are the x
  and y axes of that frame (both perpendicular to the leg), the P axis is z,
  and the S axes are the leg-frame x, y, z at A_j.  Leg 1 carries the
  platform (S1 in the tree, then the fixed joint platform_mount); legs 2..6
  meet the platform through spherical loop joints S2..S6, closed exactly at
  q = 0.
-->
<robot name="6ups" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m, rad) -->
  <xacro:arg name="rb" default="0.3"/>    <!-- base attachment radius -->
  <xacro:arg name="rp" default="0.2"/>    <!-- platform attachment radius -->
  <xacro:arg name="h" default="0.35"/>    <!-- platform height at q = 0 -->
  <xacro:arg name="db" default="0.2"/>    <!-- half angle between paired base points -->
  <xacro:arg name="dp" default="0.25"/>   <!-- half angle between paired platform points -->
  <xacro:arg name="yaw" default="0"/>     <!-- platform rotation about z at q = 0 -->

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="h" value="$(arg h)"/>
  <xacro:property name="db" value="$(arg db)"/>
  <xacro:property name="dp" value="$(arg dp)"/>
  <xacro:property name="yaw" value="$(arg yaw)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Leg j: U - P.  Defines (scope parent) for the caller:
       leg_len, tilt, az  (leg length and leg-frame rpy = 0 tilt az),
       pax, pay           (A_j in the platform frame). -->
  <xacro:macro name="up_leg" params="j">
    <xacro:property name="k" value="${(j - 1)//2}"/>
    <xacro:property name="s" value="${2*(j % 2 == 0) - 1}"/>
    <xacro:property name="b" value="${2*pi*k/3 + s*db}"/>
    <xacro:property name="p" value="${2*pi*k/3 + s*(pi/3 - dp)}"/>
    <xacro:property name="pax" value="${rp*cos(p)}" scope="parent"/>
    <xacro:property name="pay" value="${rp*sin(p)}" scope="parent"/>
    <xacro:property name="bx" value="${rb*cos(b)}"/>
    <xacro:property name="by" value="${rb*sin(b)}"/>
    <!-- leg vector A_j - B_j in the base frame -->
    <xacro:property name="dx" value="${rp*cos(p + yaw) - bx}"/>
    <xacro:property name="dy" value="${rp*sin(p + yaw) - by}"/>
    <xacro:property name="leg_len" value="${sqrt(dx**2 + dy**2 + h**2)}" scope="parent"/>
    <xacro:property name="az" value="${atan2(dy, dx)}" scope="parent"/>
    <xacro:property name="tilt" value="${atan2(sqrt(dx**2 + dy**2), h)}" scope="parent"/>

    <xacro:body name="leg${j}_lower"/>
    <xacro:body name="leg${j}_upper"/>
    <xacro:universal_joint name="U${j}" parent="base" child="leg${j}_lower"
                           xyz="${bx} ${by} 0" rpy="0 ${tilt} ${az}"
                           axis1="1 0 0" axis2="0 1 0"/>
    <!-- P along the leg; leg${j}_upper starts at B_j at q = 0 -->
    <xacro:prismatic_joint name="P${j}" parent="leg${j}_lower" child="leg${j}_upper"
                           axis="0 0 1"/>
  </xacro:macro>

  <!-- Leg 1 carries the platform -->
  <xacro:up_leg j="1"/>
  <xacro:body name="leg1_tip"/>
  <xacro:spherical_joint name="S1" parent="leg1_upper" child="leg1_tip"
                         xyz="0 0 ${leg_len}"/>
  <!-- platform_mount = inverse of the leg1_tip pose in the platform frame,
       (Rz(az - yaw) Ry(tilt), A_1); its rotation Ry(-tilt) Rz(yaw - az)
       written as URDF rpy. -->
  <xacro:property name="ca" value="${cos(az - yaw)}"/>
  <xacro:property name="sa" value="${sin(az - yaw)}"/>
  <xacro:property name="ct" value="${cos(tilt)}"/>
  <xacro:property name="st" value="${sin(tilt)}"/>
  <xacro:property name="w1" value="${ca*pax + sa*pay}"/>
  <xacro:property name="w2" value="${-sa*pax + ca*pay}"/>
  <xacro:fixed_joint name="platform_mount" parent="leg1_tip" child="platform"
                     xyz="${-ct*w1} ${-w2} ${-st*w1}"
                     rpy="${atan2(st*sa, ct)} ${atan2(-st*ca, sqrt((st*sa)**2 + ct**2))} ${atan2(-sa, ct*ca)}"/>

  <!-- Legs 2..6: the S is a spherical loop joint -->
  <xacro:macro name="ups_loop_leg" params="j">
    <xacro:up_leg j="${j}"/>
    <loop_joint name="S${j}" type="spherical">
      <link1 link="leg${j}_upper" xyz="0 0 ${leg_len}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${pax} ${pay} 0" rpy="0 ${tilt} ${az - yaw}"/>
    </loop_joint>
  </xacro:macro>
  <xacro:ups_loop_leg j="2"/>
  <xacro:ups_loop_leg j="3"/>
  <xacro:ups_loop_leg j="4"/>
  <xacro:ups_loop_leg j="5"/>
  <xacro:ups_loop_leg j="6"/>

  <!-- Actuators: the six prismatic legs -->
  <actuator joint="P1"/>
  <actuator joint="P2"/>
  <actuator joint="P3"/>
  <actuator joint="P4"/>
  <actuator joint="P5"/>
  <actuator joint="P6"/>
</robot>
