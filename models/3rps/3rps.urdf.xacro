<?xml version="1.0"?>
<!--
  3-RPS parallel manipulator (Zhao, Li, Yang, Yu, Robotica 27 (2009),
  Examples 7, 9 and 10).  See README.md in this folder.

  Geometry at q = 0 (all tree joints at zero), world frame = base frame:
    limb i (i = 1, 2, 3) at azimuth th_i = 2 pi (i - 1) / 3, radial u_i;
    base vertex      B_i = rb u_i                 (R joint, axis tangent t_i)
    platform vertex  A_i = rp u_i + h z           (S joint centre)
    platform centre  C   = h z, platform parallel to the base (not rotated).
  The leg B_i -> A_i lies in the vertical plane spanned by u_i and z, so the
  P axis is perpendicular to the R axis.

  Leg frames: the R joint frame is rotated by yaw th_i and then by the leg
  tilt about the (local) y axis, so that local y = R axis (tangent t_i) and
  local z = P axis (along the leg).  Limb 1 (th_1 = 0) carries the platform in
  the tree through its spherical joint S1 and the fixed joint platform_mount;
  limbs 2 and 3 end at the top of their legs and meet the platform through
  spherical loop joints S2 and S3, which are closed exactly at q = 0.
-->
<robot name="3rps" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) -->
  <xacro:arg name="rb" default="0.3"/>   <!-- base circumradius -->
  <xacro:arg name="rp" default="0.15"/>  <!-- platform circumradius -->
  <xacro:arg name="h" default="0.35"/>   <!-- platform height at q = 0 -->
  <!-- Actuated joints: "P" (the three prismatic legs, default) or "R" (the
       three base revolute joints, the other case of Example 9). -->
  <xacro:arg name="actuation" default="P"/>

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="h" value="$(arg h)"/>
  <xacro:property name="actuation" value="$(arg actuation)"/>

  <!-- leg length at q = 0, and leg tilt from the vertical (about local y) -->
  <xacro:property name="leg_len" value="${sqrt((rb - rp)**2 + h**2)}"/>
  <xacro:property name="leg_tilt" value="${atan2(rp - rb, h)}"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- One R-P leg; the S joint is added per limb below. -->
  <xacro:macro name="rp_leg" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:body name="leg${i}_lower"/>
    <xacro:body name="leg${i}_upper"/>
    <!-- R: at B_i, axis tangent to the base circle (local y) -->
    <xacro:revolute_joint name="R${i}" parent="base" child="leg${i}_lower"
                          xyz="${rb*cos(th)} ${rb*sin(th)} 0"
                          rpy="0 ${leg_tilt} ${th}" axis="0 1 0"/>
    <!-- P: along the leg (local z); leg${i}_upper starts at B_i at q = 0 -->
    <xacro:prismatic_joint name="P${i}" parent="leg${i}_lower" child="leg${i}_upper"
                           axis="0 0 1"/>
  </xacro:macro>

  <!-- Limb 1: R1 - P1 - S1 (in the tree) - platform -->
  <xacro:rp_leg i="1"/>
  <xacro:body name="leg1_tip"/>
  <xacro:spherical_joint name="S1" parent="leg1_upper" child="leg1_tip"
                         xyz="0 0 ${leg_len}"/>
  <!-- leg1_tip sits at A_1 with the leg-1 orientation Ry(leg_tilt); the mount
       puts the platform frame at C, parallel to the base frame. -->
  <xacro:fixed_joint name="platform_mount" parent="leg1_tip" child="platform"
                     xyz="${-rp*cos(leg_tilt)} 0 ${-rp*sin(leg_tilt)}"
                     rpy="0 ${-leg_tilt} 0"/>

  <!-- Limbs 2, 3: R - P in the tree, S as a loop joint -->
  <xacro:macro name="rps_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:rp_leg i="${i}"/>
    <loop_joint name="S${i}" type="spherical">
      <link1 link="leg${i}_upper" xyz="0 0 ${leg_len}" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0"
             rpy="0 ${leg_tilt} ${th}"/>
    </loop_joint>
  </xacro:macro>
  <xacro:rps_loop_limb i="2"/>
  <xacro:rps_loop_limb i="3"/>

  <!-- Actuators -->
  <xacro:if value="${actuation == 'P'}">
    <actuator joint="P1"/>
    <actuator joint="P2"/>
    <actuator joint="P3"/>
  </xacro:if>
  <xacro:if value="${actuation == 'R'}">
    <actuator joint="R1"/>
    <actuator joint="R2"/>
    <actuator joint="R3"/>
  </xacro:if>
</robot>
