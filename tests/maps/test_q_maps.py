"""Maps over q: the axis joints are held at the grid values exactly, the other joints solved.

Checked on a slider-crank against its closed form (written here, not taken from the code):
crank of length ``A`` turning about the origin at angle ``θ = TH0 + RA`` (``TH0``: the joint's
origin yaw), rod of length ``B`` from the crank pin to the slider pin, slider on the x axis
(the prismatic joint's origin at ``X0``). The slider pin is at ``x = A cos θ + sqrt(B² − A²
sin² θ)`` (the branch drawn, in front of the crank), so ``PS = x − X0``; the crank's drive
loses its effect (an IKS) at the dead point where crank and rod are aligned, ``θ = 0``, i.e.
``RA = −TH0`` (there ``dx/dθ = −A sin θ (1 + A cos θ / sqrt(...)) = 0``).
"""

import json

import numpy as np
import pytest

import urdfscrew as us
from slider_crank import SLIDER_CRANK, TH0, slider_value
from urdfscrew.closure.equations import closure_residual
from urdfscrew.errors import UsageError
from urdfscrew.maps.storage import differences
from urdfscrew.maps.workspace import workspace_map


@pytest.fixture(scope="module")
def crank(tmp_path_factory):
    path = tmp_path_factory.mktemp("q") / "slidercrank.urdf"
    path.write_text(SLIDER_CRANK)
    return us.load(str(path))


def joint_q(mech, name):
    return mech.model.joints[mech.model.getJointId(name)].idx_q


@pytest.mark.parametrize("axis", ["RA", "q{ra}"])
def test_a_q_map_holds_the_crank_and_finds_the_dead_point(crank, axis):
    ra = joint_q(crank, "RA")
    name = axis.format(ra=ra)
    # RA from -1.25 to -0.3 in 10 values: the dead point RA = -0.7 lies between two of them
    m = workspace_map(crank, [f"{name}=-1.25:-0.3:10"], over="q")
    assert m.reachable.all()
    values = m.axes[0].values
    ps = joint_q(crank, "PS")
    for i, v in enumerate(values):
        q = m.q[i]
        assert q[ra] == pytest.approx(v, abs=1e-12)  # the cell's coordinate is the grid's
        assert q[ps] == pytest.approx(slider_value(v), abs=1e-8)
        assert np.abs(closure_residual(crank, q)).max() < 1e-8
    assert m.fixed == {}  # nothing else is held: RB and PS follow the loop
    assert set(m.followed) == {"RB", "PS"}
    iks = [p for p in m.boundaries if p.kind == "IKS"]
    assert len(iks) == 1
    assert iks[0].coordinates[0] == pytest.approx(-TH0, abs=1e-6)
    assert iks[0].q[ra] == pytest.approx(iks[0].coordinates[0], abs=1e-12)
    # the smallest inverse index is at a grid value next to the dead point
    smallest = values[int(np.nanargmin(m.index_inverse))]
    assert abs(smallest + TH0) <= m.axes[0].step


def test_a_q_map_over_a_passive_joint_holds_it(crank):
    ps = joint_q(crank, "PS")
    ra = joint_q(crank, "RA")
    lo, hi = slider_value(0.0), slider_value(-0.6)  # crank angle 0.7 (drawn) down to 0.1
    m = workspace_map(crank, [f"PS={lo!r}:{hi!r}:5"], over="q")
    assert m.reachable.all()
    for i, v in enumerate(m.axes[0].values):
        assert m.q[i, ps] == pytest.approx(v, abs=1e-12)
        assert slider_value(m.q[i, ra]) == pytest.approx(v, abs=1e-8)


def test_a_q_map_of_a_two_dof_mechanism_holds_both_axes_and_completes_the_chart():
    five = us.load("fivebar")
    m = workspace_map(five, ["q0=-0.3:0.3:5", "q1=-0.3:0.3:5"], over="q",
                      boundaries=False)
    assert m.fixed == {}
    for i, a in enumerate(m.axes[0].values):
        for j, b in enumerate(m.axes[1].values):
            if m.reachable[i, j]:
                assert m.q[i, j, 0] == pytest.approx(a, abs=1e-12)
                assert m.q[i, j, 1] == pytest.approx(b, abs=1e-12)
    assert m.reachable.sum() >= 20
    # One axis: the fivebar moves in two freedoms, so one more joint is held (the other
    # actuator first), at its drawn value, and it is what the report says is held.
    one = workspace_map(five, ["R1_base=-0.3:0.3:5"], over="q", boundaries=False)
    assert list(one.fixed) == ["R2_base"]
    held = one.fixed["R2_base"]
    iq = joint_q(five, "R2_base")
    assert one.reachable.any()
    for i in np.flatnonzero(one.reachable):
        assert one.q[i, iq] == pytest.approx(held, abs=1e-12)
        assert one.q[i, 0] == pytest.approx(one.axes[0].values[i], abs=1e-12)


def test_a_fixed_q_is_held():
    five = us.load("fivebar")
    iq = joint_q(five, "R2_base")
    m = workspace_map(five, ["R1_base=-0.3:0.3:5"], over="q", fixed={f"q{iq}": 0.1},
                      boundaries=False)
    assert m.fixed == {"R2_base": 0.1}  # held: the joint q2 is, at the value given
    assert m.reachable.any()
    for i in np.flatnonzero(m.reachable):
        assert m.q[i, iq] == pytest.approx(0.1, abs=1e-12)


@pytest.mark.parametrize(("axes", "match"), [
    (["q7=0:1:3"], r"'q7' is not a coordinate of the map \(--over q\); accepted: .*RA"),
    (["RC=0:1:3"], r"'RC' is not a coordinate of the map"),
    (["RA=0:1:3", "q{ra}=0:1:3"], "two axes name the same coordinate"),
])
def test_bad_q_axes(crank, axes, match):
    axes = [a.format(ra=joint_q(crank, "RA")) for a in axes]
    with pytest.raises(UsageError, match=match):
        workspace_map(crank, axes, over="q")


def test_a_q_map_store_of_other_held_joints_is_not_resumed(crank, tmp_path):
    out = str(tmp_path / "m.npz")
    workspace_map(crank, ["RA=-1.0:-0.5:3"], over="q", out=out, boundaries=False)
    with np.load(out) as data:
        meta = json.loads(str(data["meta_json"]))
    # what the numbers depend on: the joints held (a store of a q map that held other
    # joints, or none as q maps did before they held their axes, is another map)
    assert meta["definition"]["held"] == ["RA"]
    old = {k: v for k, v in meta["definition"].items() if k != "held"}
    assert differences(old, meta["definition"]) == [
        "the joints held differ (the map was started holding none)"]


def test_a_q_map_drawn_at_a_change_point_holds_only_its_axis():
    # The parallelogram four-bar of tests/redundant_mechanisms.py drawn flat (theta = 0: the
    # crank along the ground, every pin on the x axis) is at its change point, where the
    # parallelogram and antiparallelogram branches meet: the velocity closure there has two
    # freedoms, every configuration around it one (Grübler: 3 (4 - 1) - 2 * 4 = 1). A q map
    # over the crank RA must hold RA alone, as it does drawn at theta = 0.7; holding a second
    # joint at its drawn value would leave every cell but RA = 0 unreachable. On the
    # parallelogram branch the coupler translates and the rocker turns with the crank:
    # RB = -RA and RC = RA (each joint's angle is its link's relative to its parent's).
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from redundant_mechanisms import parallelogram

    mech = us.Mechanism.from_urdf_string(parallelogram(theta=0.0))
    m = workspace_map(mech, ["RA=-0.5:0.5:11"], over="q", boundaries=False)
    assert m.fixed == {}
    assert set(m.followed) == {"RB", "RC"}
    assert np.asarray(m.reachable).all()
    ra, rb, rc = (joint_q(mech, j) for j in ("RA", "RB", "RC"))
    q = np.asarray(m.q)
    np.testing.assert_allclose(q[:, ra], m.axes[0].values, atol=1e-12)
    for row in q:
        assert np.abs(closure_residual(mech, row)).max() < 1e-9
    # the branch followed on each side of the change point: the parallelogram's, or the
    # antiparallelogram's, whose crank pin C is the parallelogram's C1 = D + B mirrored about
    # the line B-D (the other meeting of the circles |C - B| = 0.4, |C - D| = 0.2); with the
    # coupler at angle phi = atan2(C - B) and the rocker D->C at beta, RB = phi - RA and
    # RC = beta - phi (the drawn coupler and rocker both point along +x).
    d = np.array([0.4, 0.0])
    for row in q:
        a = row[ra]
        b = 0.2 * np.array([np.cos(a), np.sin(a)])
        c1 = d + b
        u = (d - b) / np.linalg.norm(d - b)
        c2 = b + 2.0 * ((c1 - b) @ u) * u - (c1 - b)
        phi = np.arctan2(*(c2 - b)[::-1])
        beta = np.arctan2(*(c2 - d)[::-1])
        para = np.allclose([row[rb], row[rc]], [-a, a], atol=1e-9)
        anti = np.allclose(np.angle(np.exp(1j * (np.array([row[rb], row[rc]])
                                                 - [phi - a, beta - phi]))), 0.0, atol=1e-9)
        assert para or anti
