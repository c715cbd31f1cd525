"""A slider-crank fixture and its closed form (the derivation is in the docstring of
tests/maps/test_q_maps.py): crank ``A`` about the origin at ``θ = TH0 + RA``, rod ``B``, slider
on the x axis with its joint's origin at ``X0``; the crank's dead point (an IKS) is at
``RA = −TH0``.
"""

import math

A, B, TH0, X0 = 0.1, 0.25, 0.7, 0.3

SLIDER_CRANK = f"""<?xml version="1.0"?>
<robot name="slidercrank">
  <mechanism base="ground" platform="slider"/>
  <link name="ground"/><link name="crank"/><link name="rod"/><link name="slider"/>
  <joint name="RA" type="revolute">
    <parent link="ground"/><child link="crank"/>
    <origin xyz="0 0 0" rpy="0 0 {TH0!r}"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1" velocity="1"/>
  </joint>
  <joint name="RB" type="revolute">
    <parent link="crank"/><child link="rod"/>
    <origin xyz="{A!r} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.3" upper="6.3" effort="1" velocity="1"/>
  </joint>
  <joint name="PS" type="prismatic">
    <parent link="ground"/><child link="slider"/>
    <origin xyz="{X0!r} 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <loop_joint name="RC" type="revolute">
    <link1 link="rod" xyz="{B!r} 0 0" rpy="0 0 0"/>
    <link2 link="slider" xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </loop_joint>
  <actuator joint="RA"/>
</robot>
"""


def slider_value(ra: float) -> float:
    """The prismatic joint's value at crank joint value ``ra`` (module docstring)."""
    th = TH0 + ra
    return A * math.cos(th) + math.sqrt(B**2 - (A * math.sin(th)) ** 2) - X0
