<?xml version="1.0"?>
<!--
  Rotational (revolute-only) Delta robot (Zhao, Li, Yang, Yu, Robotica 27
  (2009), Example 4), with each parallelogram modelled as a real closed loop.
  See README.md in this folder.

  Each limb has seven revolute joints R1..R7:
    R1, R2, R3 parallel to the tangent t_i of the base circle;
    R4, R5, R6, R7 (the parallelogram) parallel to each other and
    perpendicular to R1..R3.
  Topology of limb i (the link frames carry the yaw th_i: local x = radial
  u_i, local y = tangent t_i, local z = up):
    base -R1- upper_arm -R2- elbow_bar
    elbow_bar -R4- rod_a -R6- wrist_bar
    elbow_bar -R5- rod_b -R7 (revolute loop joint)- wrist_bar
    wrist_bar -R3- platform   (limb 1 in the tree; limbs 2, 3: loop joints)
  The elbow bar and the wrist bar both lie along t_i (length e) and are
  parallel; the rods (length lf) lie in the vertical plane of u_i at q = 0.
  The parallelogram plane is spanned by t_i and the rod direction d_i, so the
  parallelogram axes are n_i = t_i x d_i / lf (perpendicular to t_i).

  Geometry at q = 0 (world frame = base frame, the platform hangs below):
    R1 at B_i = rb u_i; upper arm of length la, alpha below the horizontal;
    elbow  E_i = B_i + la (cos(alpha) u_i - sin(alpha) z)
    wrist  W_i = rp u_i + zp z  (on the R3 axis), |W_i - E_i| = lf
    platform centre C = zp z, platform parallel to the base.
-->
<robot name="rdelta" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Dimensions (m, rad) -->
  <xacro:arg name="rb" default="0.2"/>     <!-- base radius (R1 axes) -->
  <xacro:arg name="rp" default="0.06"/>    <!-- platform radius (R3 axes) -->
  <xacro:arg name="la" default="0.2"/>     <!-- upper arm length R1 -> R2 -->
  <xacro:arg name="lf" default="0.45"/>    <!-- parallelogram rod length -->
  <xacro:arg name="e" default="0.08"/>     <!-- parallelogram width (bar length) -->
  <xacro:arg name="alpha" default="0.5"/>  <!-- upper arm angle below horizontal -->

  <xacro:property name="rb" value="$(arg rb)"/>
  <xacro:property name="rp" value="$(arg rp)"/>
  <xacro:property name="la" value="$(arg la)"/>
  <xacro:property name="lf" value="$(arg lf)"/>
  <xacro:property name="bar" value="$(arg e)"/>  <!-- "e" itself is the math constant in xacro -->
  <xacro:property name="alpha" value="$(arg alpha)"/>

  <!-- elbow relative to B_i, in the limb frame -->
  <xacro:property name="ex" value="${la*cos(alpha)}"/>
  <xacro:property name="ez" value="${-la*sin(alpha)}"/>
  <!-- rod vector d = W_i - E_i in the limb frame (pointing down) -->
  <xacro:property name="dx" value="${rp - rb - ex}"/>
  <xacro:property name="dz" value="${-sqrt(lf**2 - dx**2)}"/>
  <!-- platform height (negative: below the base) -->
  <xacro:property name="zp" value="${ez + dz}"/>
  <!-- parallelogram axis n = t x d / lf, t = (0 1 0) -->
  <xacro:property name="n_axis" value="${dz/lf} 0 ${-dx/lf}"/>

  <mechanism base="base" platform="platform"/>

  <xacro:body name="base"/>
  <xacro:body name="platform"/>

  <!-- Limb i up to the wrist bar, including the parallelogram loop R7. -->
  <xacro:macro name="delta_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:property name="p" value="limb${i}"/>
    <xacro:body name="${p}_upper_arm"/>
    <xacro:body name="${p}_elbow_bar"/>
    <xacro:body name="${p}_rod_a"/>
    <xacro:body name="${p}_rod_b"/>
    <xacro:body name="${p}_wrist_bar"/>
    <!-- actuated shoulder, axis t_i -->
    <xacro:revolute_joint name="${p}_R1" parent="base" child="${p}_upper_arm"
                          xyz="${rb*cos(th)} ${rb*sin(th)} 0" rpy="0 0 ${th}" axis="0 1 0"/>
    <!-- elbow, axis t_i; the elbow bar frame is at the middle of the bar -->
    <xacro:revolute_joint name="${p}_R2" parent="${p}_upper_arm" child="${p}_elbow_bar"
                          xyz="${ex} 0 ${ez}" axis="0 1 0"/>
    <!-- parallelogram: R4, R5 at the ends of the elbow bar -->
    <xacro:revolute_joint name="${p}_R4" parent="${p}_elbow_bar" child="${p}_rod_a"
                          xyz="0 ${-bar/2} 0" axis="${n_axis}"/>
    <xacro:revolute_joint name="${p}_R5" parent="${p}_elbow_bar" child="${p}_rod_b"
                          xyz="0 ${bar/2} 0" axis="${n_axis}"/>
    <!-- R6 at the lower end of rod_a; the wrist bar frame is at its R6 end -->
    <xacro:revolute_joint name="${p}_R6" parent="${p}_rod_a" child="${p}_wrist_bar"
                          xyz="${dx} 0 ${dz}" axis="${n_axis}"/>
    <!-- R7 closes the parallelogram: lower end of rod_b = far end of wrist bar -->
    <loop_joint name="${p}_R7" type="revolute">
      <link1 link="${p}_rod_b" xyz="${dx} 0 ${dz}" rpy="0 0 0"/>
      <link2 link="${p}_wrist_bar" xyz="0 ${bar} 0" rpy="0 0 0"/>
      <axis xyz="${n_axis}"/>
    </loop_joint>
  </xacro:macro>

  <!-- Limb 1 carries the platform through its R3 (axis t_1) -->
  <xacro:delta_limb i="1"/>
  <xacro:body name="limb1_tip"/>
  <xacro:revolute_joint name="limb1_R3" parent="limb1_wrist_bar" child="limb1_tip"
                        xyz="0 ${bar/2} 0" axis="0 1 0"/>
  <!-- limb1_tip sits at W_1, parallel to the base frame (th_1 = 0) -->
  <xacro:fixed_joint name="platform_mount" parent="limb1_tip" child="platform"
                     xyz="${-rp} 0 0"/>

  <!-- Limbs 2, 3 meet the platform through revolute loop joints R3 -->
  <xacro:macro name="delta_loop_limb" params="i">
    <xacro:property name="th" value="${2*pi*(i - 1)/3}"/>
    <xacro:delta_limb i="${i}"/>
    <loop_joint name="limb${i}_R3" type="revolute">
      <link1 link="limb${i}_wrist_bar" xyz="0 ${bar/2} 0" rpy="0 0 0"/>
      <link2 link="platform" xyz="${rp*cos(th)} ${rp*sin(th)} 0" rpy="0 0 ${th}"/>
      <axis xyz="0 1 0"/>   <!-- t_i, in the wrist bar frame -->
    </loop_joint>
  </xacro:macro>
  <xacro:delta_loop_limb i="2"/>
  <xacro:delta_loop_limb i="3"/>

  <!-- Actuators: the three shoulder joints -->
  <actuator joint="limb1_R1"/>
  <actuator joint="limb2_R1"/>
  <actuator joint="limb3_R1"/>
</robot>
