<?xml version="1.0"?>
<!--
  Planar four-bar linkage (crank-rocker by default).  See README.md in this
  folder.  A pure linkage: no platform.

  Everything lies in the plane z = 0; every joint axis is z.
    ground pivots  A = (0, 0), D = (ground, 0)
    crank   A -> B, B = crank (cos theta, sin theta)
    coupler B -> C, rocker C -> D, with |C - B| = coupler, |D - C| = rocker;
    of the two assembly modes, mode = +1 puts C to the left of B -> D
    (above the ground line for the defaults), mode = -1 to the right.
  Tree: ground -RA- crank -RB- coupler -RC- rocker; the loop is closed by the
  revolute loop joint RD between the rocker and the ground, exactly at q = 0.
  All link frames are parallel to the ground frame (joint origins carry
  translations only); each link frame sits at its proximal joint.
  Spatial Grubler-Kutzbach gives 6 (4 - 1) - 5 * 4 = -2; the true mobility
  is 1.
-->
<robot name="fourbar" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:include filename="../macros.urdf.xacro"/>

  <!-- Link lengths (m) and crank angle at q = 0 (rad) -->
  <xacro:arg name="ground" default="0.4"/>
  <xacro:arg name="crank" default="0.15"/>
  <xacro:arg name="coupler" default="0.35"/>
  <xacro:arg name="rocker" default="0.3"/>
  <xacro:arg name="theta" default="1.0"/>
  <xacro:arg name="mode" default="1"/>

  <xacro:property name="g" value="$(arg ground)"/>
  <xacro:property name="a" value="$(arg crank)"/>
  <xacro:property name="b" value="$(arg coupler)"/>
  <xacro:property name="c" value="$(arg rocker)"/>
  <xacro:property name="theta" value="$(arg theta)"/>
  <xacro:property name="mode" value="$(arg mode)"/>

  <!-- B, then C by intersecting the circles (B, b) and (D, c) -->
  <xacro:property name="bx" value="${a*cos(theta)}"/>
  <xacro:property name="by" value="${a*sin(theta)}"/>
  <xacro:property name="Dx" value="${g - bx}"/>          <!-- D - B -->
  <xacro:property name="Dy" value="${-by}"/>
  <xacro:property name="bd" value="${sqrt(Dx**2 + Dy**2)}"/>
  <xacro:property name="along" value="${(b**2 - c**2 + bd**2)/(2*bd)}"/>
  <xacro:property name="off" value="${sqrt(b**2 - along**2)}"/>
  <xacro:property name="cx" value="${bx + (along*Dx - mode*off*Dy)/bd}"/>
  <xacro:property name="cy" value="${by + (along*Dy + mode*off*Dx)/bd}"/>

  <mechanism base="ground"/>

  <xacro:body name="ground"/>
  <xacro:body name="crank"/>
  <xacro:body name="coupler"/>
  <xacro:body name="rocker"/>

  <xacro:revolute_joint name="RA" parent="ground" child="crank" axis="0 0 1"/>
  <xacro:revolute_joint name="RB" parent="crank" child="coupler"
                        xyz="${bx} ${by} 0" axis="0 0 1"/>
  <xacro:revolute_joint name="RC" parent="coupler" child="rocker"
                        xyz="${cx - bx} ${cy - by} 0" axis="0 0 1"/>
  <loop_joint name="RD" type="revolute">
    <link1 link="rocker" xyz="${g - cx} ${-cy} 0" rpy="0 0 0"/>
    <link2 link="ground" xyz="${g} 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>

  <!-- Input: the crank -->
  <actuator joint="RA"/>
</robot>
