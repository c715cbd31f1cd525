"""A slider-crank with its slider as a prismatic loop joint (tests/closure/test_actuator_walk.py
derives it; tests/slider_crank.py is another, with the slider a tree joint).

Crank a = 0.1 about the origin, drawn at θ0 = 60°; rod b = 0.3; the slider on the x axis (a
prismatic loop joint); the crank actuated. With the crank at θ the slider is at
``x = a cos θ ± √(b² − a² sin² θ)``; the file draws the + branch.
"""

from __future__ import annotations

import math

A, B, TH0 = 0.1, 0.3, math.pi / 3

SLIDER_CRANK = f"""<?xml version="1.0"?>
<robot name="slider_crank">
  <mechanism base="ground" platform="slider"/>
  <link name="ground"/><link name="crank"/><link name="rod"/><link name="slider"/>
  <joint name="RA" type="continuous"><parent link="ground"/><child link="crank"/>
    <origin xyz="0 0 0" rpy="0 0 {TH0!r}"/><axis xyz="0 0 1"/></joint>
  <joint name="RB" type="continuous"><parent link="crank"/><child link="rod"/>
    <origin xyz="{A} 0 0" rpy="0 0 {-(TH0 + math.asin(A * math.sin(TH0) / B))!r}"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="RC" type="continuous"><parent link="rod"/><child link="slider"/>
    <origin xyz="{B} 0 0" rpy="0 0 {math.asin(A * math.sin(TH0) / B)!r}"/>
    <axis xyz="0 0 1"/></joint>
  <loop_joint name="PS" type="prismatic">
    <link1 link="ground" xyz="0 0 0" rpy="0 0 0"/>
    <link2 link="slider" xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </loop_joint>
  <actuator joint="RA"/>
</robot>
"""


def branch_x(theta: float, sign: float = 1.0) -> float:
    return A * math.cos(theta) + sign * math.sqrt(B**2 - (A * math.sin(theta)) ** 2)
