<?xml version="1.0"?>
<!--
  Planar 3-RRR parallel manipulator (Zhao, Li, Yang, Yu, Robotica 27 (2009),
  Example 6).  See README.md in this folder.

  Everything lies in the plane z = 0 and every joint axis is z.
  Limb i (i = 1, 2, 3), th_i = 2 pi (i - 1) / 3:
    base joint      B_i = rb (cos th_i, sin th_i)            (actuated)
    platform joint  A_i = (x, y) + rp (cos(th_i + phi), sin(th_i + phi))
    elbow joint     E_i: |E_i - B_i| = l1, |A_i - E_i| = l2; of the two
                    assembly modes, elbow = +1 puts E_i to the left of
                    B_i -> A_i, elbow = -1 to the right.
  The platform frame sits at (x, y), rotated by phi about z.
  All link frames except the platform are parallel to the base frame
  (joint origins carry translations only).  Limb 1 carries the platform in
  the tree (R1_platform, then the fixed joint platform_mount); limbs 2 and 3
  meet the platform through revolute loop joints R2_platform, R3_platform
  (axis z), closed exactly at q = 0.  The default pose is not symmetric, so
  that it is clear of the singular configurations.
-->
<robot name="3rrr" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m) and platform pose at q = 0 (m, rad) -->
  <xacro:arg name="rb" default="0.4"/>    <!-- base circumradius -->
  <xacro:arg name="rp" default="0.12"/>   <!-- platform circumradius -->
  <xacro:arg name="l1" default="0.25"/>   <!-- proximal link B_i -> E_i -->
  <xacro:arg name="l2" default="0.25"/>   <!-- distal link E_i -> A_i -->
  <xacro:arg name="x" default="0.02"/>
  <xacro:arg name="y" default="0.01"/>
  <xacro:arg name="phi" default="0.2"/>
  <xacro:arg name="elbow" default="1"/>   <!-- assembly mode, +1 or -1 -->

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="l1" value="$(arg l1)"/>
  <xacro:property name="l2" value="$(arg l2)"/>
  <xacro:property name="px" value="$(arg x)"/>
  <xacro:property name="py" value="$(arg y)"/>
  <xacro:property name="phi" value="$(arg phi)"/>
  <xacro:property name="elbow" value="$(arg elbow)"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i: base R and elbow R.  The macro also defines (scope parent)
       the platform-joint offset from the elbow, dist_x/dist_y, and the
       platform joint position ax/ay, for use by the caller. -->
  <xacro:macro name="rr_leg" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:property name="bx" value="${rb*cos(th)}"/>
    <xacro:property name="by" value="${rb*sin(th)}"/>
    <xacro:property name="ax" value="${px + rp*cos(th + phi)}" scope="parent"/>
    <xacro:property name="ay" value="${py + rp*sin(th + phi)}" scope="parent"/>
    <!-- circle intersection: elbow from B_i (radius l1) and A_i (radius l2) -->
    <xacro:property name="Dx" value="${ax - bx}"/>
    <xacro:property name="Dy" value="${ay - by}"/>
    <xacro:property name="D" value="${sqrt(Dx**2 + Dy**2)}"/>
    <xacro:property name="a" value="${(l1**2 - l2**2 + D**2)/(2*D)}"/>
    <xacro:property name="hh" value="${sqrt(l1**2 - a**2)}"/>
    <xacro:property name="ex" value="${bx + (a*Dx - elbow*hh*Dy)/D}"/>
    <xacro:property name="ey" value="${by + (a*Dy + elbow*hh*Dx)/D}"/>
    <xacro:property name="dist_x" value="${ax - ex}" scope="parent"/>
    <xacro:property name="dist_y" value="${ay - ey}" scope="parent"/>

    <xacro:body name="proximal${i}"/>
    <xacro:body name="distal${i}"/>
    <xacro:revolute_joint name="R${i}_base" parent="base" child="proximal${i}"
                          xyz="${bx} ${by} 0" axis="0 0 1"/>
    <xacro:revolute_joint name="R${i}_elbow" parent="proximal${i}" child="distal${i}"
                          xyz="${ex - bx} ${ey - by} 0" axis="0 0 1"/>
  </xacro:macro>

  <!-- Limb 1 carries the platform -->
  <xacro:rr_leg i="1"/>
  <xacro:body name="tip1"/>
  <xacro:revolute_joint name="R1_platform" parent="distal1" child="tip1"
                        xyz="${dist_x} ${dist_y} 0" axis="0 0 1"/>
  <xacro:fixed_joint name="platform_mount" parent="tip1" child="platform"
                     xyz="${px - ax} ${py - ay} 0" rpy="0 0 ${phi}"/>

  <!-- Limbs 2, 3: the platform joint is a revolute loop joint -->
  <xacro:macro name="rrr_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:rr_leg i="${i}"/>
    <loop_joint name="R${i}_platform" type="revolute">
      <link1 link="distal${i}" xyz="${dist_x} ${dist_y} 0" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0" rpy="0 0 ${-phi}"/>
      <axis xyz="0 0 1"/>
    </loop_joint>
  </xacro:macro>
  <xacro:rrr_loop_limb i="2"/>
  <xacro:rrr_loop_limb i="3"/>

  <!-- Actuators: the three base joints -->
  <actuator joint="R1_base"/>
  <actuator joint="R2_base"/>
  <actuator joint="R3_base"/>
</robot>
