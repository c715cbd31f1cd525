<?xml version="1.0"?>
<!--
  Planar parallelogram four-bar linkage.  See README.md in this folder.
  A pure linkage: no platform.

  Everything lies in the plane z = 0; every joint axis is z.
    ground pivots  A = (0, 0), D = (ground, 0)
    crank   A -> B, B = crank (cos theta, sin theta)
    coupler B -> C, C = B + (ground, 0)   (parallel to the ground)
    rocker  C -> D                         (parallel to the crank)
  Tree: ground -RA- crank -RB- coupler -RC- rocker; the loop is closed by the
  revolute loop joint RD between the rocker and the ground, exactly at q = 0.
  All link frames are parallel to the ground frame; each link frame sits at
  its proximal joint.  Mobility 1 (the coupler translates on a circle);
  spatial Grubler-Kutzbach gives -2.  Keep theta away from 0 and pi, where
  the parallelogram folds flat and can switch to the anti-parallelogram.
-->
<robot name="parallelogram" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Link lengths (m) and crank angle at q = 0 (rad) -->
  <xacro:arg name="ground" default="0.4"/>   <!-- = coupler length -->
  <xacro:arg name="crank" default="0.2"/>    <!-- = rocker length -->
  <xacro:arg name="theta" default="1.2"/>

  <xacro:property name="g" value="$(arg ground)"/>
  <xacro:property name="a" value="$(arg crank)"/>
  <xacro:property name="theta" value="$(arg theta)"/>
  <xacro:property name="bx" value="${a*cos(theta)}"/>
  <xacro:property name="by" value="${a*sin(theta)}"/>

  <mechanism base="ground"/>

  <xacro:body name="ground"/>
  <xacro:body name="crank"/>
  <xacro:body name="coupler"/>
  <xacro:body name="rocker"/>

  <xacro:revolute_joint name="RA" parent="ground" child="crank" axis="0 0 1"/>
  <xacro:revolute_joint name="RB" parent="crank" child="coupler"
                        xyz="${bx} ${by} 0" axis="0 0 1"/>
  <xacro:revolute_joint name="RC" parent="coupler" child="rocker"
                        xyz="${g} 0 0" axis="0 0 1"/>
  <loop_joint name="RD" type="revolute">
    <link1 link="rocker" xyz="${-bx} ${-by} 0" rpy="0 0 0"/>
    <link2 link="ground" xyz="${g} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>

  <!-- Input: the crank -->
  <actuator joint="RA"/>
</robot>
