"""A generic spatial 4R loop (a rigid structure), for tests/analysis and tests/cli.

Derivation in tests/analysis/test_structure.py: mobility 0, every joint rate zero.
"""

from __future__ import annotations

import numpy as np

#: Joint points (world, at q = 0, m) and axes of R1..R4: generic, chosen by hand.
POINTS = ([0, 0, 0], [0.3, 0.05, 0.1], [0.35, 0.32, -0.05], [-0.02, 0.28, 0.15])
AXES = ([0.2, 0.1, 1], [1, 0.3, -0.2], [-0.1, 1, 0.4], [0.5, -0.3, 0.8])


def skew_4r(path) -> str:
    """Write the 4R (base → L1 → L2 → L3 by R1..R3, loop joint R4 from L3 to the base)."""
    p = [np.asarray(x, dtype=float) for x in POINTS]
    a = [np.asarray(x, dtype=float) / np.linalg.norm(x) for x in AXES]

    def f(v) -> str:
        return " ".join(f"{x:.12g}" for x in v)

    inertia = ('<inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6"'
               ' ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>')
    s = ['<?xml version="1.0"?>', '<robot name="skew4r">']
    s += [f'<link name="{n}">{inertia}</link>' for n in ("base", "L1", "L2", "L3")]
    parents, prev = ("base", "L1", "L2"), np.zeros(3)
    for i in range(3):
        s.append(f'<joint name="R{i + 1}" type="revolute"><parent link="{parents[i]}"/>'
                 f'<child link="L{i + 1}"/><origin xyz="{f(p[i] - prev)}" rpy="0 0 0"/>'
                 f'<axis xyz="{f(a[i])}"/><limit lower="-3" upper="3" effort="1"'
                 ' velocity="1"/></joint>')
        prev = p[i]
    s.append(f'<loop_joint name="R4" type="revolute"><link1 link="L3" xyz="{f(p[3] - p[2])}"'
             f' rpy="0 0 0"/><link2 link="base" xyz="{f(p[3])}" rpy="0 0 0"/>'
             f'<axis xyz="{f(a[3])}"/></loop_joint>')
    s += ['<actuator joint="R1"/>', '</robot>']
    f_path = path / "skew4r.urdf"
    f_path.write_text("\n".join(s) + "\n")
    return str(f_path)


def locked_r1(path) -> str:
    """The 4R with a platform P on L1 by a prismatic Pz along z, R1 and Pz actuated.

    The 4R loop holds L1 (mobility 0 of the loop: R1's rate is zero in every motion); P slides
    on L1: the platform has 1 DOF (a translation along z) and only Pz can move.
    """
    text = open(skew_4r(path)).read()
    inertia = ('<inertial><origin xyz="0 0 0"/><mass value="0.001"/><inertia ixx="1e-6"'
               ' ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>')
    text = text.replace('<actuator joint="R1"/>', (
        f'<link name="P">{inertia}</link>'
        '<joint name="Pz" type="prismatic"><parent link="L1"/><child link="P"/>'
        '<origin xyz="0.1 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"'
        ' effort="1" velocity="1"/></joint><actuator joint="R1"/><actuator joint="Pz"/>'))
    f_path = path / "locked_r1.urdf"
    f_path.write_text(text)
    return str(f_path)
