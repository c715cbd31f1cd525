<?xml version="1.0"?>
<!--
  Shared xacro macros for the urdfscrew bundled mechanisms.

  Include from a model one directory below with
      <xacro:include filename="../macros.urdf.xacro"/>
  (PyPI xacro resolves a relative include against the directory of the
  including file, so no ROS package lookup is needed).

  Conventions
  * A joint's frame is its child link's frame; the joint axis passes through
    the frame origin and is expressed in that frame.
  * Every link carries a tiny inertia (1e-3 kg, 1e-6 kg m^2) so that
    Pinocchio builds a regular model; the mechanisms are kinematic models.
  * Composite joints (spherical, universal, cylindrical) are written as chains
    of 1-DOF URDF joints about ONE point, with massless-in-spirit intermediate
    links named "<name>_link1", "<name>_link2", ...
-->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="urdfscrew_macros">

  <!-- Joint-limit defaults: generous, so that the limits never matter for
       instantaneous analysis. -->
  <xacro:property name="rev_lim" value="3.14"/>
  <xacro:property name="pri_lim" value="1.0"/>
  <xacro:property name="lim_effort" value="100"/>
  <xacro:property name="lim_velocity" value="10"/>

  <!-- A simple rigid link: a tiny point inertia at the link origin. -->
  <xacro:macro name="body" params="name mass:=1e-3 inertia:=1e-6">
    <link name="${name}">
      <inertial>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <mass value="${mass}"/>
        <inertia ixx="${inertia}" ixy="0" ixz="0"
                 iyy="${inertia}" iyz="0" izz="${inertia}"/>
      </inertial>
    </link>
  </xacro:macro>

  <!-- 1-DOF joint helpers (axis expressed in the joint = child frame). -->
  <xacro:macro name="revolute_joint"
               params="name parent child xyz:='0 0 0' rpy:='0 0 0' axis:='0 0 1'
                       lower:=${-rev_lim} upper:=${rev_lim}">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="${lim_effort}" velocity="${lim_velocity}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="prismatic_joint"
               params="name parent child xyz:='0 0 0' rpy:='0 0 0' axis:='0 0 1'
                       lower:=${-pri_lim} upper:=${pri_lim}">
    <joint name="${name}" type="prismatic">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${xyz}" rpy="${rpy}"/>
      <axis xyz="${axis}"/>
      <limit lower="${lower}" upper="${upper}" effort="${lim_effort}" velocity="${lim_velocity}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="fixed_joint" params="name parent child xyz:='0 0 0' rpy:='0 0 0'">
    <joint name="${name}" type="fixed">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="${xyz}" rpy="${rpy}"/>
    </joint>
  </xacro:macro>

  <!--
    Spherical joint S = three revolute joints about one point.
      ${name}_x : parent          -> ${name}_link1, axis x of the joint frame
      ${name}_y : ${name}_link1   -> ${name}_link2, axis y
      ${name}_z : ${name}_link2   -> child,         axis z
    xyz/rpy place the joint frame (the centre of the S) in the parent frame;
    the three axes are the x, y, z axes of that frame at q = 0 (mutually
    orthogonal, hence never singular at q = 0).  The child frame is the joint
    frame, i.e. it sits at the centre of the S.
  -->
  <xacro:macro name="spherical_joint" params="name parent child xyz:='0 0 0' rpy:='0 0 0'">
    <xacro:body name="${name}_link1"/>
    <xacro:body name="${name}_link2"/>
    <xacro:revolute_joint name="${name}_x" parent="${parent}" child="${name}_link1"
                          xyz="${xyz}" rpy="${rpy}" axis="1 0 0"/>
    <xacro:revolute_joint name="${name}_y" parent="${name}_link1" child="${name}_link2"
                          axis="0 1 0"/>
    <xacro:revolute_joint name="${name}_z" parent="${name}_link2" child="${child}"
                          axis="0 0 1"/>
  </xacro:macro>

  <!--
    Universal joint U = two revolute joints about one point.
      ${name}_1 : parent        -> ${name}_link1, axis axis1
      ${name}_2 : ${name}_link1 -> child,         axis axis2
    Both axes are given in the joint frame (placed by xyz/rpy in the parent
    frame); they must be perpendicular.  The child frame is the joint frame.
  -->
  <xacro:macro name="universal_joint"
               params="name parent child xyz:='0 0 0' rpy:='0 0 0' axis1:='1 0 0' axis2:='0 1 0'">
    <xacro:body name="${name}_link1"/>
    <xacro:revolute_joint name="${name}_1" parent="${parent}" child="${name}_link1"
                          xyz="${xyz}" rpy="${rpy}" axis="${axis1}"/>
    <xacro:revolute_joint name="${name}_2" parent="${name}_link1" child="${child}"
                          axis="${axis2}"/>
  </xacro:macro>

  <!--
    Cylindrical joint C = a revolute and a prismatic joint on the same axis.
      ${name}_R : parent        -> ${name}_link1, rotation about axis
      ${name}_P : ${name}_link1 -> child,         translation along axis
    The child frame is the joint frame at q = 0.
  -->
  <xacro:macro name="cylindrical_joint"
               params="name parent child xyz:='0 0 0' rpy:='0 0 0' axis:='0 0 1'">
    <xacro:body name="${name}_link1"/>
    <xacro:revolute_joint name="${name}_R" parent="${parent}" child="${name}_link1"
                          xyz="${xyz}" rpy="${rpy}" axis="${axis}"/>
    <xacro:prismatic_joint name="${name}_P" parent="${name}_link1" child="${child}"
                           axis="${axis}"/>
  </xacro:macro>

</robot>
