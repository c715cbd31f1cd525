"""World placements of links (urdfscrew.mechanism.link_placements)."""

from __future__ import annotations

import numpy as np

import urdfscrew as us
from urdfscrew.mechanism.link_placements import link_placements

#: base -- j1 (revolute z at the origin) -- a -- j2 (revolute z, 0.3 along a's x) -- b, and a
#: link c fixed to b 0.1 above it.
CHAIN = """<robot name="chain">
  <link name="base"/><link name="a"/><link name="b"/><link name="c"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0.3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="f" type="fixed"><parent link="b"/><child link="c"/><origin xyz="0 0 0.1"/>
  </joint>
</robot>"""


def rz(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_placements_by_hand(tmp_path):
    (tmp_path / "chain.urdf").write_text(CHAIN)
    mech = us.load(str(tmp_path / "chain.urdf"), platform="")
    t1, t2 = 0.4, -1.1
    qs = np.array([[0.0, 0.0], [t1, t2], [np.nan, np.nan]])
    T, missing = link_placements(mech.model, qs, ["a", "b", "c", "nowhere"])
    assert missing == ("nowhere",)
    assert T.shape == (3, 4, 4, 4)
    # b at q = (t1, t2): origin R(t1)·(0.3, 0, 0), rotation Rz(t1 + t2); c 0.1 above b
    b_origin = rz(t1) @ [0.3, 0, 0]
    assert np.allclose(T[1, 1, :3, 3], b_origin)
    assert np.allclose(T[1, 1, :3, :3], rz(t1 + t2))
    assert np.allclose(T[1, 2, :3, 3], b_origin + [0, 0, 0.1])
    assert np.allclose(T[0, 0], np.eye(4))
    assert np.all(np.isnan(T[1, 3])) and np.all(np.isnan(T[2]))  # unknown link, NaN row
