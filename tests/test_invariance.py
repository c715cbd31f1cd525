"""Invariance (seeded property tests): rigid motions of the whole mechanism, a change of length
unit, and relabelling leave every result unchanged.

For every bundled model with a platform:

- **rigid motion**: the rendered URDF wrapped in a new root link ``world`` with a fixed joint
  world → base at a random origin (parallel_geometry.wrap_in_world). The same q is a
  configuration of both models (a fixed joint adds no coordinate), so many motions are checked
  with the batched analysis (``BatchPlan(moved).analyse(qs)`` against the original's) on the
  drawn configuration, nearby ones and, for the 3-RPR and 3-RPS, a singular one; a few motions
  per model are checked with the full ``us.analyse``, including that the described constraint
  lines move with the mechanism. 20 motions per model by default, 1000 under ``--long``.
- **unit**: every length argument (from each model's README) times 1000 (m → mm); prismatic
  coordinates of q scale with it.
- **relabelling**: every joint and link renamed, links shuffled, joints and loop joints listed in
  reverse order (so limbs are numbered differently and Pinocchio orders q differently).

DOF, motion type, constraint orders, redundancy, mechanism mobility, singularity flags and the
generic order must be identical; the unit-free indices equal to 1e-6 relative (both below 1e-6
at a singular configuration).
"""

from __future__ import annotations

import random
import re
import xml.etree.ElementTree as ET
from dataclasses import fields

import numpy as np
import pinocchio as pin
import pytest

import urdfscrew as us
from parallel_geometry import (
    RPS,
    assemble_rps,
    rigid_transform,
    rpr_concurrent_phi,
    rps_example10_pose,
    wrap_in_world,
)
from urdfscrew.analysis.singularities import nearby_configurations
from urdfscrew.batch.plan import BatchPlan
from urdfscrew.formats.models import (
    bundled_model_names,
    bundled_models_dir,
    read_model_text,
    resolve_model,
)

#: Length arguments of each model (the "Arguments (m...)" paragraph of its README); angles,
#: modes and actuation flags are not lengths.
LENGTH_ARGS = {
    "3rps": ("rb", "rp", "h"),
    "3upu": ("rb", "rp", "h"),
    "rdelta": ("rb", "rp", "la", "lf", "e"),
    "3rrr": ("rb", "rp", "l1", "l2", "x", "y"),
    "3rpr": ("rb", "rp", "x", "y"),
    "6ups": ("rb", "rp", "h"),
    "3prrr": ("l1", "l2", "r"),
    "3prs": ("rb", "rp", "h"),
    "agileeye": ("r",),
    "fivebar": ("base", "l1", "l2", "x", "y"),
}
MODELS = sorted(LENGTH_ARGS)
TOL = us.DEFAULT_TOL


def test_every_bundled_model_with_a_platform_is_covered():
    with_platform = [n for n in bundled_model_names()
                     if us.load(n).platform is not None]
    assert sorted(with_platform) == MODELS


def defaults(model: str) -> dict[str, str]:
    text = (bundled_models_dir() / model / f"{model}.urdf.xacro").read_text()
    return dict(re.findall(r'<xacro:arg\s+name="([^"]+)"\s+default="([^"]*)"', text))


def test_length_arguments_are_declared_by_the_models():
    for model, names in LENGTH_ARGS.items():
        d = defaults(model)
        assert set(names) <= set(d), model
        for n in names:
            float(d[n])


# --------------------------------------------------------------------------------------------
# Comparison helpers
# --------------------------------------------------------------------------------------------
def same_index(a: float, b: float) -> bool:
    if np.isnan(a) or np.isnan(b):
        return bool(np.isnan(a) and np.isnan(b))
    if a < 1e-6 or b < 1e-6:  # singular: both ≈ 0, relative comparison meaningless
        return a < 1e-6 and b < 1e-6
    return abs(a - b) <= 1e-6 * abs(a)


def facts(a: us.Analysis) -> dict:
    m, s = a.mobility, a.singularity
    return {"dof": m.dof, "type": m.motion_type, "constraint_order": m.constraint_order,
            "redundant": m.redundant_constraints, "mechanism": m.mechanism, "idle": m.idle,
            "gk": m.grubler_kutzbach, "lie_closed": m.lie_closed, "locked_dof": m.locked_dof,
            "limbs": sorted((lb.motion.order, lb.constraint.order) for lb in m.limbs),
            "flags": (s.inverse, s.direct, s.constraint, s.underactuated),
            "generic": s.generic_constraint_order, "lost": len(s.lost),
            "motions": len(s.motions)}


def assert_same_analysis(a1: us.Analysis, a2: us.Analysis) -> None:
    assert facts(a2) == facts(a1)
    for k, v in a1.singularity.indices.items():
        assert same_index(v, a2.singularity.indices[k]), (k, v, a2.singularity.indices[k])
    t1, t2 = a1.transmission, a2.transmission  # power coefficients (analysis.transmission)
    assert (t1 is None) == (t2 is None)
    if t1 is not None:
        for name in ("input", "output", "constraint"):
            x, y = getattr(t1, name), getattr(t2, name)
            assert (x is None) == (y is None), name
            if x is not None:
                x, y = sorted(v for v in x if v is not None), sorted(v for v in y if v is not None)
                assert len(x) == len(y) and all(map(same_index, x, y)), (name, x, y)
        assert (t1.lti is None) == (t2.lti is None)
        assert t1.lti is None or same_index(t1.lti, t2.lti)


def assert_same_batch(b1, b2, sort_limbs: bool = False) -> None:
    for f in fields(b1):
        x, y = getattr(b1, f.name), getattr(b2, f.name)
        if f.name.startswith("index_"):
            assert all(same_index(p, q) for p, q in zip(x, y, strict=True)), (f.name, x, y)
        elif f.name == "stack_singular_values":
            np.testing.assert_allclose(y, x, rtol=1e-6, atol=1e-9)
        elif f.name == "limb_constraint_orders" and sort_limbs:
            np.testing.assert_array_equal(np.sort(y, axis=1), np.sort(x, axis=1))
        elif isinstance(x, np.ndarray):
            np.testing.assert_array_equal(y, x, err_msg=f.name)
        else:
            assert y == x, f.name


def transform(T: pin.SE3, rows: np.ndarray) -> np.ndarray:
    """Screws (twists or wrenches, ray coordinates) moved by T: (R s ; R s0 + p × R s)."""
    rows = np.atleast_2d(rows)
    s = rows[:, :3] @ T.rotation.T
    return np.hstack([s, rows[:, 3:] @ T.rotation.T + np.cross(T.translation, s)])


def assert_system_moved(orig: us.ScrewSystem, moved: us.ScrewSystem, T: pin.SE3) -> None:
    assert moved.order == orig.order
    for row in transform(T, orig.basis):
        assert moved.residual(row) < 1e-7


# --------------------------------------------------------------------------------------------
# Configurations checked per model
# --------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def setups() -> dict:
    """Per model: (mechanism, rendered URDF, [configurations], drawn analysis)."""
    out = {}
    for model in MODELS:
        mech = us.load(model)
        state = mech.assemble()
        states = [state, *nearby_configurations(mech, state, TOL, samples=3, step=0.05)]
        if model == "3rpr":  # the direct singularity of seed Example 8
            states.append(mech.assemble(pose=(0, 0, 0, 0, 0, rpr_concurrent_phi())))
        if model == "3rps":  # the constraint singularity of seed Example 10
            R, c, _ = rps_example10_pose()
            states.append(assemble_rps(mech, R, c)[0])
        out[model] = (mech, read_model_text(resolve_model(model)), states)
    return out


def test_the_checked_configurations_include_singular_ones(setups):
    mech, _, states = setups["3rpr"]
    assert us.analyse(mech, states[-1], finite=False).singularity.direct
    mech, _, states = setups["3rps"]
    assert us.analyse(mech, states[-1], finite=False).singularity.constraint
    for model in MODELS:
        assert len(setups[model][2]) >= 3, model


def random_motion(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A random rigid motion: direction uniform, distance 0.1 to 1000 (log-uniform)."""
    d = rng.normal(size=3)
    xyz = d / np.linalg.norm(d) * 10.0 ** rng.uniform(-1.0, 3.0)
    rpy = rng.uniform(-np.pi, np.pi, 3) * np.array([1.0, 0.5, 1.0])
    return xyz, rpy


# --------------------------------------------------------------------------------------------
# Rigid motions
# --------------------------------------------------------------------------------------------
@pytest.mark.parametrize("model", MODELS)
def test_rigid_motions_batched(model, setups, long_profile):
    mech, text, states = setups[model]
    qs = np.array([s.q for s in states])
    ref = BatchPlan(mech).analyse(qs)
    rng = np.random.default_rng(sum(map(ord, model)))
    n = 1000 if long_profile else 20
    for _ in range(n):
        xyz, rpy = random_motion(rng)
        moved = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy), model)
        assert moved.length == pytest.approx(mech.length, rel=1e-9)
        assert_same_batch(ref, BatchPlan(moved).analyse(qs))


@pytest.mark.parametrize("model", MODELS)
def test_rigid_motions_full_analysis_and_lines_move(model, setups, long_profile):
    mech, text, states = setups[model]
    rng = np.random.default_rng(1000 + sum(map(ord, model)))
    n = 20 if long_profile else 2
    originals = [us.analyse(mech, s, finite=False) for s in states]
    for _ in range(n):
        xyz, rpy = random_motion(rng)
        T = rigid_transform(xyz, rpy)
        moved = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy), model)
        for state, a1 in zip(states, originals, strict=True):
            st2 = moved.assemble(q=state.q)
            assert st2.iterations == 0 or np.abs(st2.q - state.q).max() < 1e-8
            a2 = us.analyse(moved, st2, finite=False)
            assert_same_analysis(a1, a2)
            m1, m2 = a1.mobility, a2.mobility
            assert_system_moved(m1.platform_constraint, m2.platform_constraint, T)
            assert_system_moved(m1.platform_motion, m2.platform_motion, T)
            for l1, l2 in zip(m1.limbs, m2.limbs, strict=True):
                assert l1.joints == l2.joints
                assert_system_moved(l1.constraint, l2.constraint, T)
                # a described 1-system (the 3-RPS force, the 3-UPU couple) moves with it
                if l1.constraint.order == 1:
                    d1, d2 = (lb.to_dict()["constraints"][0] for lb in (l1, l2))
                    assert d2["kind"] == d1["kind"]
                    rd = T.rotation @ np.array(d1["direction"])
                    assert np.linalg.norm(np.cross(rd, d2["direction"])) < 1e-8
                    if d1["kind"] == "line":
                        p = T.rotation @ np.array(d1["point"]) + T.translation
                        off = p - np.array(d2["point"])
                        assert np.linalg.norm(np.cross(off, rd)) < 1e-8 * max(1.0, np.linalg.norm(
                            xyz))
            if a1.singularity.motions and not a1.singularity.constraint:
                # uncontrolled motions (DKS): the locked motion system, moved
                assert_system_moved(us.ScrewSystem([t.vector for t in a1.singularity.motions]),
                                    us.ScrewSystem([t.vector for t in a2.singularity.motions]),
                                    T)
            for t in a2.singularity.motions:  # gained or uncontrolled: platform motions
                assert m2.platform_motion.residual(t.vector) < 1e-7


def test_the_3rps_constraint_force_of_limb_2_moves_to_the_transformed_line(setups):
    # Hand check of one described line: limb 2's force passes through A_2 = rp u_2 + h z along
    # t_2 (seed Example 10, README); after the motion it passes through T A_2 along R t_2.
    mech, text, states = setups["3rps"]
    xyz, rpy = np.array([0.4, -1.1, 2.5]), np.array([0.3, -0.2, 1.4])
    T = rigid_transform(xyz, rpy)
    moved = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy))
    a = us.analyse(moved, moved.assemble(q=states[0].q), finite=False)
    th = 2 * np.pi / 3
    a2 = np.array([RPS["rp"] * np.cos(th), RPS["rp"] * np.sin(th), RPS["h"]])
    t2 = np.array([-np.sin(th), np.cos(th), 0.0])
    (force,) = a.mobility.limbs[1].constraint.interpretable_basis()
    assert force.kind == "line"
    assert np.linalg.norm(np.cross(force.direction, T.rotation @ t2)) < 1e-9
    point = T.rotation @ a2 + T.translation
    assert np.linalg.norm(force.vector[3:] - np.cross(point, force.vector[:3])) < 1e-9


def test_gained_motion_at_the_3rps_constraint_singularity_moves_with_the_mechanism(setups):
    mech, text, states = setups["3rps"]
    a1 = us.analyse(mech, states[-1], finite=False)
    assert a1.singularity.constraint and len(a1.singularity.motions) == 1
    xyz, rpy = [1.0, 2.0, 3.0], [0.1, 0.2, 0.3]
    moved = us.Mechanism.from_urdf_string(wrap_in_world(text, xyz, rpy))
    a2 = us.analyse(moved, moved.assemble(q=states[-1].q), finite=False)
    assert_system_moved(us.ScrewSystem([a1.singularity.motions[0].vector]),
                        us.ScrewSystem([a2.singularity.motions[0].vector]),
                        rigid_transform(xyz, rpy))


# --------------------------------------------------------------------------------------------
# Change of unit: m -> mm
# --------------------------------------------------------------------------------------------
def to_mm(mech: us.Mechanism, mm: us.Mechanism, q: np.ndarray) -> np.ndarray:
    out = mm.reference_q()
    for name in mech.free_joints:
        v = mech.joint_value(q, name)
        if mech.description.joint(name).type == "prismatic":
            v *= 1000.0
        mm.set_joint_value(out, name, v)
    return mm.apply_mimic(out)


@pytest.mark.parametrize("model", MODELS)
def test_millimetres_give_the_same_results(model, setups):
    mech, _, states = setups[model]
    args = defaults(model)
    mm = us.load(model, {k: repr(float(args[k]) * 1000.0) for k in LENGTH_ARGS[model]})
    assert mm.length == pytest.approx(1000.0 * mech.length, rel=1e-9)
    q_mm = []
    for state in states:
        st = mm.assemble(q=to_mm(mech, mm, state.q))
        assert st.iterations <= 2
        q_mm.append(st.q)
        assert_same_analysis(us.analyse(mech, state, finite=False),
                             us.analyse(mm, st, finite=False))
    assert_same_batch(BatchPlan(mech).analyse(np.array([s.q for s in states])),
                      BatchPlan(mm).analyse(np.array(q_mm)))
    # the drawn configuration assembles to the same one, in mm
    np.testing.assert_allclose(mm.assemble().q, to_mm(mech, mm, mech.assemble().q), atol=1e-6)


@pytest.mark.parametrize("model", MODELS)
def test_millimetres_with_finite_motion(model):
    # The finite-motion check steps in unit-free coordinates too (prismatic divided by L).
    args = defaults(model)
    a1 = us.analyse(us.load(model))
    a2 = us.analyse(us.load(model, {k: repr(float(args[k]) * 1000.0)
                                    for k in LENGTH_ARGS[model]}))
    f1, f2 = a1.mobility.finite, a2.mobility.finite
    assert (f1.first_order, f1.finite) == (f2.first_order, f2.finite)
    # The ratios agree to O(step) only: re-assembly takes the minimum-norm Newton step in raw
    # joint coordinates (radians and length units), so "the nearest closed configuration"
    # weighs prismatic joints differently in mm (differences up to 1.4e-3 seen, for the 3-RPR,
    # with the step ε = 1e-3; the decision threshold is 0.5).
    np.testing.assert_allclose(f2.ratios, f1.ratios, atol=5e-3)


# --------------------------------------------------------------------------------------------
# Relabelling
# --------------------------------------------------------------------------------------------
def relabel(text: str, seed: int) -> tuple[str, dict[str, str], dict[str, str]]:
    """Rename every joint and link; shuffle links; reverse joints and loop joints.

    Returns:
        (URDF text, joint map old -> new, link map old -> new).
    """
    rng = random.Random(seed)
    root = ET.fromstring(text)
    link_names = [e.get("name") for e in root.iter("link")]
    joint_names = [e.get("name") for e in root.iter("joint")]
    joint_names += [e.get("name") for e in root.iter("loop_joint")]
    lnew = rng.sample(range(10 * len(link_names)), len(link_names))
    jnew = rng.sample(range(10 * len(joint_names)), len(joint_names))
    lmap = {n: f"body_{k:03d}" for n, k in zip(link_names, lnew, strict=True)}
    jmap = {n: f"pair_{k:03d}" for n, k in zip(joint_names, jnew, strict=True)}
    for e in root.iter("link"):
        e.set("name", lmap[e.get("name")])
    for tag in ("joint", "loop_joint"):
        for e in root.iter(tag):
            e.set("name", jmap[e.get("name")])
            for sub in ("parent", "child", "link1", "link2"):
                if e.find(sub) is not None:
                    e.find(sub).set("link", lmap[e.find(sub).get("link")])
            if e.find("mimic") is not None:
                e.find("mimic").set("joint", jmap[e.find("mimic").get("joint")])
    mech = root.find("mechanism")
    for attr in ("base", "platform"):
        if mech.get(attr):
            mech.set(attr, lmap[mech.get(attr)])
    for e in root.iter("actuator"):
        e.set("joint", jmap[e.get("joint")])
    kids = list(root)
    for e in kids:
        root.remove(e)
    by_tag = {t: [e for e in kids if e.tag == t] for t in ("link", "joint", "loop_joint")}
    rng.shuffle(by_tag["link"])
    order = [e for e in kids if e.tag not in by_tag] + by_tag["link"]
    order += by_tag["joint"][::-1] + by_tag["loop_joint"][::-1]
    root.extend(order)
    return ET.tostring(root, encoding="unicode"), jmap, lmap


def map_q(mech: us.Mechanism, other: us.Mechanism, q: np.ndarray, jmap: dict) -> np.ndarray:
    out = other.reference_q()
    for name in mech.free_joints:
        other.set_joint_value(out, jmap[name], mech.joint_value(q, name))
    return other.apply_mimic(out)


@pytest.mark.parametrize("model", MODELS)
def test_relabelling_and_reordering_do_not_change_results(model, setups):
    mech, text, states = setups[model]
    # Pinocchio orders q differently (the first of a few seeds that does so: with two limbs a
    # relabelling can keep the order by chance), and the limbs are numbered differently
    for seed in range(sum(map(ord, model)), sum(map(ord, model)) + 10):
        new_text, jmap, lmap = relabel(text, seed=seed)
        other = us.Mechanism.from_urdf_string(new_text, f"{model}-relabelled")
        back = {v: k for k, v in jmap.items()}
        if [back[n] for n in other.joint_names] != mech.joint_names:
            break
    else:
        pytest.fail(f"{model}: no relabelling reorders q")
    assert other.platform == lmap[mech.platform] and other.base == lmap[mech.base]
    assert other.actuators == tuple(jmap[a] for a in mech.actuators)
    assert other.length == pytest.approx(mech.length, rel=1e-9)
    # limbs are found again, with their joints renamed (and numbered in the new file order)
    limbs1 = {frozenset(lb.joints): lb for lb in mech.limbs}
    limbs2 = {frozenset(back[j] for j in lb.joints): lb for lb in other.limbs}
    assert set(limbs1) == set(limbs2)
    q2 = []
    for state in states:
        st2 = other.assemble(q=map_q(mech, other, state.q, jmap))
        q2.append(st2.q)
        a1, a2 = us.analyse(mech, state, finite=False), us.analyse(other, st2, finite=False)
        assert_same_analysis(a1, a2)
        ident = pin.SE3.Identity()
        assert_system_moved(a1.mobility.platform_constraint, a2.mobility.platform_constraint,
                            ident)
        by_joints = {frozenset(back[j] for j in lb.joints): lb for lb in a2.mobility.limbs}
        for lb in a1.mobility.limbs:
            assert_system_moved(lb.constraint, by_joints[frozenset(lb.joints)].constraint, ident)
    assert_same_batch(BatchPlan(mech).analyse(np.array([s.q for s in states])),
                      BatchPlan(other).analyse(np.array(q2)), sort_limbs=True)


@pytest.mark.parametrize("model", MODELS)
def test_relabelled_drawn_configuration_assembles_to_the_same_pose(model, setups):
    mech, text, _ = setups[model]
    new_text, jmap, lmap = relabel(text, seed=7)
    other = us.Mechanism.from_urdf_string(new_text)
    s1, s2 = mech.assemble(), other.assemble()
    for name in mech.free_joints:
        assert other.joint_value(s2.q, jmap[name]) == pytest.approx(
            mech.joint_value(s1.q, name), abs=1e-8)


# --------------------------------------------------------------------------------------------
# Frame placement: every revolute joint's frame slid along its own axis (issue 12, item 5)
# --------------------------------------------------------------------------------------------
def _xyz(text: str | None) -> np.ndarray:
    return np.array([float(v) for v in (text or "0 0 0").split()])


def _origin(elem: ET.Element) -> ET.Element:
    origin = elem.find("origin")
    return ET.SubElement(elem, "origin") if origin is None else origin


def slide_revolute_frames(urdf: str, shifts: dict[str, float]) -> str:
    """The same mechanism with each named revolute joint's frame moved by ``d`` along its axis.

    The joint origin gets ``+ R_origin (d a)`` (``a`` the unit axis, in the joint frame); since
    the joint rotates about ``a``, the child link's frame is then the old one translated by
    ``d a`` at every q, so everything fixed in the child link (origins of its child joints,
    loop-joint frames on it, inertial, visual and collision origins) gets ``− d a``, in the
    child frame: every body, joint axis and centre of mass stays where it was.
    """
    root = ET.fromstring(urdf)
    joints = {j.get("name"): j for j in root.iter("joint")}
    for name, d in shifts.items():
        j = joints[name]
        assert j.get("type") in ("revolute", "continuous"), name
        axis = _xyz(j.find("axis").get("xyz") if j.find("axis") is not None else "1 0 0")
        shift = d * axis / np.linalg.norm(axis)
        origin = _origin(j)
        rot = pin.rpy.rpyToMatrix(*_xyz(origin.get("rpy")))
        origin.set("xyz", " ".join(repr(float(v)) for v in _xyz(origin.get("xyz")) + rot @ shift))
        child = j.find("child").get("link")

        def back(elem: ET.Element, attr: str = "xyz", shift=shift) -> None:
            elem.set(attr, " ".join(repr(float(v)) for v in _xyz(elem.get(attr)) - shift))

        for k in root.iter("joint"):
            if k.find("parent").get("link") == child:
                back(_origin(k))
        for lj in root.iter("loop_joint"):
            for side in ("link1", "link2"):
                if lj.find(side).get("link") == child:
                    back(lj.find(side))
        for ln in root.iter("link"):
            if ln.get("name") == child:
                for tag in ("inertial", "visual", "collision"):
                    for e in ln.findall(tag):
                        back(_origin(e))
    return ET.tostring(root, encoding="unicode")


def revolute_joints(urdf: str) -> list[str]:
    return [j.get("name") for j in ET.fromstring(urdf).iter("joint")
            if j.get("type") in ("revolute", "continuous")]


#: Invariance to frame placement holds to round-off: compare to this (unit-free quantities,
#: lengths relative to L).
PLACEMENT_TOL = 1e-9


@pytest.fixture(scope="module")
def slid() -> dict:
    """Per bundled model: (mechanism, the same with its revolute frames slid, configurations)."""
    out = {}
    for model in bundled_model_names():
        text = read_model_text(resolve_model(model))
        mech = us.Mechanism.from_urdf_string(text, model)
        rng = np.random.default_rng(sum(map(ord, model)))
        names = revolute_joints(text)
        # a different amount per joint, of either sign, up to twice the characteristic length
        amounts = rng.uniform(0.2, 2.0, len(names)) * rng.choice([-1.0, 1.0], len(names))
        shifts = {n: float(a) * mech.length for n, a in zip(names, amounts, strict=True)}
        other = us.Mechanism.from_urdf_string(slide_revolute_frames(text, shifts), model)
        state = mech.assemble()
        states = [state]
        if mech.platform is not None:
            states += nearby_configurations(mech, state, TOL, samples=3, step=0.05)
        out[model] = (mech, other, states, shifts)
    return out


def test_the_slid_models_cover_every_bundled_model_and_move_every_revolute_frame(slid):
    assert sorted(slid) == sorted(bundled_model_names())
    for model, (mech, other, _, shifts) in slid.items():
        assert shifts, model  # every bundled model has revolute joints
        q = mech.reference_q()
        mech.update(q)
        other.update(q)
        for name in shifts:  # the joint frame really moved, along its axis
            j = mech.model.getJointId(name)
            moved = other.data.oMi[j].translation - mech.data.oMi[j].translation
            assert np.linalg.norm(moved) == pytest.approx(abs(shifts[name]), rel=1e-9)
            axis = mech.joint_screws(q)[mech.joint_names.index(name)].screw.direction
            assert np.linalg.norm(np.cross(moved, axis)) < 1e-12 * mech.length


def _same_points(p1, p2, length: float) -> None:
    assert (p1 is None) == (p2 is None)
    if p1 is not None:
        assert np.linalg.norm(np.asarray(p1) - np.asarray(p2)) <= PLACEMENT_TOL * length


def _same_screw(s1, s2, length: float) -> None:
    """The same screw, sign and amplitude included (ray coordinates, moments over L)."""
    assert (s1 is None) == (s2 is None)
    if s1 is not None:
        scale = np.array([1, 1, 1, 1 / length, 1 / length, 1 / length])
        v1, v2 = np.asarray(s1.vector) * scale, np.asarray(s2.vector) * scale
        assert np.linalg.norm(v1 - v2) <= PLACEMENT_TOL * np.linalg.norm(v1), (v1, v2)


def _same_system(a: us.ScrewSystem, b: us.ScrewSystem) -> None:
    assert a.order == b.order and a.translations == b.translations
    for row in a.basis:
        assert b.residual(row) <= PLACEMENT_TOL
    np.testing.assert_allclose(b.singular_values, a.singular_values, atol=PLACEMENT_TOL)


def _same_described(a: us.ScrewSystem, b: us.ScrewSystem, length: float) -> None:
    """The same system, described alike: its name, the kinds of its interpretable basis, the
    span of its couples and of its lines; each screw itself where it is the only one of its
    kind (within a subspace of several, the basis is any, chosen by round-off)."""
    _same_system(a, b)
    assert a.name("wrench") == b.name("wrench")
    assert a.kinds() == b.kinds()
    sa, sb = a.interpretable_basis(), b.interpretable_basis()
    for kind in set(a.kinds()):
        ka = [s for s, k in zip(sa, a.kinds(), strict=True) if k == kind]
        kb = [s for s, k in zip(sb, b.kinds(), strict=True) if k == kind]
        if len(ka) == 1:
            _same_screw(ka[0], kb[0], length)
        else:
            _same_system(us.ScrewSystem([s.vector for s in ka], length=length),
                         us.ScrewSystem([s.vector for s in kb], length=length))


@pytest.mark.parametrize("model", bundled_model_names())
def test_sliding_revolute_frames_changes_no_length_centre_or_joint_centre(model, slid):
    mech, other, states, _ = slid[model]
    assert other.length == pytest.approx(mech.length, rel=PLACEMENT_TOL)
    for state in states:
        st2 = other.assemble(q=state.q)
        np.testing.assert_allclose(st2.q, state.q, atol=1e-12)
        c1, c2 = mech.scale(state).centre, other.scale(st2).centre
        _same_points(c1, c2, mech.length)
        for p1, p2 in zip(mech.joint_centres(state), other.joint_centres(st2), strict=True):
            _same_points(p1, p2, mech.length)
        # where joints are drawn: centres, and for prismatic joints their neighbours' centres
        for p1, p2 in zip(mech.edge_points(state), other.edge_points(st2), strict=True):
            _same_points(p1, p2, mech.length)


@pytest.mark.parametrize("model", [m for m in bundled_model_names()
                                   if us.load(m).platform is not None])
def test_sliding_revolute_frames_changes_no_order_index_or_reported_screw(model, slid):
    mech, other, states, _ = slid[model]
    L = mech.length
    for state in states:
        st2 = other.assemble(q=state.q)
        a1, a2 = us.analyse(mech, state, finite=False), us.analyse(other, st2, finite=False)
        assert facts(a2) == facts(a1)
        i1, i2 = a1.singularity.indices, a2.singularity.indices
        assert set(i1) == set(i2)
        for k in i1:
            assert abs(i1[k] - i2[k]) <= PLACEMENT_TOL, (k, i1[k], i2[k])
        m1, m2 = a1.mobility, a2.mobility
        _same_system(m1.platform_constraint, m2.platform_constraint)
        _same_system(m1.platform_motion, m2.platform_motion)
        for l1, l2 in zip(m1.limbs, m2.limbs, strict=True):
            assert l1.joints == l2.joints
            _same_system(l1.motion, l2.motion)
            _same_described(l1.constraint, l2.constraint, L)
        _same_described(m1.platform_constraint, m2.platform_constraint, L)
        if a1.actuation is not None:
            act1, act2 = a1.actuation, a2.actuation
            for s1, s2 in zip(act1.elimination_screws, act2.elimination_screws, strict=True):
                _same_screw(s1, s2, L)
            for s1, s2 in zip(act1.actuation_screws, act2.actuation_screws, strict=True):
                _same_screw(s1, s2, L)
            np.testing.assert_allclose(act2.transmission, act1.transmission,
                                       atol=PLACEMENT_TOL)
            np.testing.assert_allclose(act2.canonical, act1.canonical, atol=PLACEMENT_TOL)
            t1, t2 = a1.transmission, a2.transmission
            for name in ("input", "output", "constraint"):
                x, y = getattr(t1, name), getattr(t2, name)
                assert (x is None) == (y is None), name
                if x is not None:
                    np.testing.assert_allclose(np.array(y, dtype=float),
                                               np.array(x, dtype=float), atol=PLACEMENT_TOL)
        if a1.singularity.motions:
            _same_system(us.ScrewSystem([t.vector for t in a1.singularity.motions]),
                         us.ScrewSystem([t.vector for t in a2.singularity.motions]))
    qs = np.array([s.q for s in states])
    b1, b2 = BatchPlan(mech).analyse(qs), BatchPlan(other).analyse(qs)
    for f in fields(b1):
        x, y = getattr(b1, f.name), getattr(b2, f.name)
        if isinstance(x, np.ndarray) and x.dtype.kind == "f":
            np.testing.assert_allclose(y, x, atol=PLACEMENT_TOL, err_msg=f.name)
        elif isinstance(x, np.ndarray):
            np.testing.assert_array_equal(y, x, err_msg=f.name)
        else:
            assert y == x, f.name


@pytest.mark.parametrize("model", [m for m in bundled_model_names()
                                   if us.load(m).platform is not None])
def test_batched_and_single_configuration_centres_agree(model, slid):
    # one rule (decision_frame.decision_centres) for both paths
    mech, _, states, _ = slid[model]
    _, centres = BatchPlan(mech).gather(np.array([s.q for s in states]))
    for state, c in zip(states, centres, strict=True):
        np.testing.assert_allclose(c, mech.scale(state).centre, atol=1e-12 * mech.length)
