<?xml version="1.0"?>
<!--
  Planar 3-RPR parallel manipulator (Zhao, Li, Yang, Yu, Robotica 27 (2009),
  Example 8, where the base revolute joints are the actuators).
  See README.md in this folder.

  Everything lies in the plane z = 0; every revolute axis is z.
  Limb i (i = 1, 2, 3), th_i = 2 pi (i - 1) / 3:
    base joint      B_i = rb (cos th_i, sin th_i)            (actuated R)
    platform joint  A_i = (x, y) + rp (cos(th_i + phi), sin(th_i + phi))
    prismatic joint along the leg B_i -> A_i.
  The platform frame sits at (x, y), rotated by phi about z.  All other
  link frames are parallel to the base frame, so the P axis is the unit
  vector of B_i -> A_i.  Limb 1 carries the platform in the tree
  (R1_platform, then the fixed joint platform_mount); limbs 2 and 3 meet the
  platform through revolute loop joints R2_platform, R3_platform (axis z),
  closed exactly at q = 0.  The default pose is not symmetric, so that it
  is clear of the singular configurations of Example 8 (the three lines
  through A_i perpendicular to the legs concurrent or parallel).
-->
<robot name="3rpr" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) and platform pose at q = 0 (m, rad) -->
  <xacro:arg name="rb" default="0.4"/>    <!-- base circumradius -->
  <xacro:arg name="rp" default="0.15"/>   <!-- platform circumradius -->
  <xacro:arg name="x" default="0.02"/>
  <xacro:arg name="y" default="0.01"/>
  <xacro:arg name="phi" default="0.3"/>
  <!-- Actuated joints: "R" (the base revolute joints, Example 8, default)
       or "P" (the three prismatic legs, the usual 3-RPR). -->
  <xacro:arg name="actuation" default="R"/>

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="px" value="$(arg x)"/>
  <xacro:property name="py" value="$(arg y)"/>
  <xacro:property name="phi" value="$(arg phi)"/>
  <xacro:property name="actuation" value="$(arg actuation)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i: base R and P.  Also defines (scope parent) the leg vector
       Dx/Dy = A_i - B_i and the platform joint position ax/ay. -->
  <xacro:macro name="rp_leg" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:property name="bx" value="${rb*cos(th)}"/>
    <xacro:property name="by" value="${rb*sin(th)}"/>
    <xacro:property name="ax" value="${px + rp*cos(th + phi)}" scope="parent"/>
    <xacro:property name="ay" value="${py + rp*sin(th + phi)}" scope="parent"/>
    <xacro:property name="Dx" value="${ax - bx}" scope="parent"/>
    <xacro:property name="Dy" value="${ay - by}" scope="parent"/>
    <xacro:property name="D" value="${sqrt(Dx**2 + Dy**2)}"/>

    <xacro:body name="leg${i}_base"/>
    <xacro:body name="leg${i}_slider"/>
    <xacro:revolute_joint name="R${i}_base" parent="base" child="leg${i}_base"
                          xyz="${bx} ${by} 0" axis="0 0 1"/>
    <!-- leg${i}_slider starts at B_i at q = 0 -->
    <xacro:prismatic_joint name="P${i}" parent="leg${i}_base" child="leg${i}_slider"
                           axis="${Dx/D} ${Dy/D} 0"/>
  </xacro:macro>

  <!-- Limb 1 carries the platform -->
  <xacro:rp_leg i="1"/>
  <xacro:body name="tip1"/>
  <xacro:revolute_joint name="R1_platform" parent="leg1_slider" child="tip1"
                        xyz="${Dx} ${Dy} 0" axis="0 0 1"/>
  <xacro:fixed_joint name="platform_mount" parent="tip1" child="platform"
                     xyz="${px - ax} ${py - ay} 0" rpy="0 0 ${phi}"/>

  <!-- Limbs 2, 3: the platform joint is a revolute loop joint -->
  <xacro:macro name="rpr_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:rp_leg i="${i}"/>
    <loop_joint name="R${i}_platform" type="revolute">
      <link1 link="leg${i}_slider" xyz="${Dx} ${Dy} 0" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0" rpy="0 0 ${-phi}"/>
      <axis xyz="0 0 1"/>
    </loop_joint>
  </xacro:macro>
  <xacro:rpr_loop_limb i="2"/>
  <xacro:rpr_loop_limb i="3"/>

  <!-- Actuators -->
  <xacro:if value="${actuation == 'R'}">
    <actuator joint="R1_base"/>
    <actuator joint="R2_base"/>
    <actuator joint="R3_base"/>
  </xacro:if>
  <xacro:if value="${actuation == 'P'}">
    <actuator joint="P1"/>
    <actuator joint="P2"/>
    <actuator joint="P3"/>
  </xacro:if>
</robot>
