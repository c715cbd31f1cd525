"""Screw-level mobility (``us.platform_mobility``) and the Lie bracket / Lie-closure test.

Every expected value is derived by hand (comments) from Zhao, Li, Yang, Yu, Robotica 27 (2009)
§4.1-4.2 and Example 10, or from elementary screw theory; nothing is copied from the code's
output.

Conventions: ray coordinates, line (s ; r x s), couple (0 ; s), twist (w ; v_O),
wrench (f ; m_O), reciprocal product a o b = a_s . b_0 + b_s . a_0.
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us
from urdfscrew.analysis.mobility import is_lie_closed

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])
O3 = np.zeros(3)
THETAS = np.radians([0.0, 120.0, 240.0])


# ---------------------------------------------------------------------------
# Independent helpers (numpy only)
# ---------------------------------------------------------------------------


def radial(th):
    """Unit radial vector r^ at azimuth th (horizontal)."""
    return np.array([np.cos(th), np.sin(th), 0.0])


def tangent(th):
    """Unit tangent t = z x r^ at azimuth th."""
    return np.array([-np.sin(th), np.cos(th), 0.0])


def lvec(s, r):
    s = np.asarray(s, dtype=float)
    s = s / np.linalg.norm(s)
    return np.concatenate([s, np.cross(np.asarray(r, dtype=float), s)])


def cvec(s):
    s = np.asarray(s, dtype=float)
    return np.concatenate([O3, s / np.linalg.norm(s)])


def rodrigues(axis, angle):
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


def move(rows, rot, p):
    """Rigid motion x -> R x + p of screws: s' = R s, s0' = R s0 + p x R s."""
    rows = np.asarray(rows, dtype=float)
    s = rows[:, :3] @ rot.T
    s0 = rows[:, 3:] @ rot.T + np.cross(p, s)
    return np.hstack([s, s0])


def to_mm(rows):
    """Lengths times 1000: the moment part scales (s0' = 1000 s0)."""
    rows = np.asarray(rows, dtype=float).copy()
    rows[:, 3:] *= 1000.0
    return rows


def as_rows(screws):
    return np.array([sc.vector for sc in screws])


def parallel(a, b, tol=1e-9):
    a, b = np.asarray(a, float), np.asarray(b, float)
    return np.linalg.norm(np.cross(a, b)) <= tol * np.linalg.norm(a) * np.linalg.norm(b)


def summary(res):
    return (res.dof, res.translations, res.rotations, res.constraint_order,
            res.redundant_constraints, tuple(lb.motion.order for lb in res.limbs),
            tuple(lb.constraint.order for lb in res.limbs), res.lie_closed, res.locked_dof,
            res.mechanism, res.idle)


# ---------------------------------------------------------------------------
# Seed Example 4: rotational Delta, each limb as SEVEN serial R (the seed's own model)
# ---------------------------------------------------------------------------

# Numeric values of the seed's symbols (Fig. 10): h platform height of R1, h1 height of R2,
# a, b distances of R1, R2 from the limb z-axis, c distance of R5 from the z-axis, e the
# parallelogram width. Generic: h*b + a*h1 != 0 (see below).
H, H1, A, B, C, E = 0.45, 0.30, 0.25, 0.10, 0.15, 0.08


def seed_delta_limb_local():
    """S1..S7 of §4.2 in the limb frame (x along R3, y along R6), built with us.line.

    A line along x through (0, y, z) has moment (0, z, -y); along y through (x, 0, z),
    moment (-z, 0, x). Matching the seed's coordinates:
      S1 = (1 0 0; 0 h a)          -> x-line through (0, -a, h)
      S2 = (1 0 0; 0 h1 -b)        -> x-line through (0, b, h1)
      S3 = (1 0 0; 0 0 0)          -> the x-axis
      S4 = (0 1 0; -h1 0 -(c+e))   -> y-line through (-(c+e), 0, h1)
      S5 = (0 1 0; -h1 0 -c)       -> y-line through (-c, 0, h1)
      S6 = (0 1 0; 0 0 0)          -> the y-axis
      S7 = (0 1 0; 0 0 -e)         -> y-line through (-e, 0, 0)
    """
    return [
        us.line(X, (0, -A, H)),
        us.line(X, (0, B, H1)),
        us.line(X, O3),
        us.line(Y, (-(C + E), 0, H1)),
        us.line(Y, (-C, 0, H1)),
        us.line(Y, O3),
        us.line(Y, (-E, 0, 0)),
    ]


def test_seed_delta_limb_coordinates_match_the_paper():
    rows = as_rows(seed_delta_limb_local())
    expected = np.array([
        [1, 0, 0, 0, H, A],
        [1, 0, 0, 0, H1, -B],
        [1, 0, 0, 0, 0, 0],
        [0, 1, 0, -H1, 0, -(C + E)],
        [0, 1, 0, -H1, 0, -C],
        [0, 1, 0, 0, 0, 0],
        [0, 1, 0, 0, 0, -E],
    ], dtype=float)
    np.testing.assert_allclose(rows, expected, atol=1e-15)


def test_seed_delta_one_limb_is_a_5_system_with_a_couple_along_z():
    # S1-S3 = (0; 0, h, a), S2-S3 = (0; 0, h1, -b): independent iff h b + a h1 != 0, so they
    # give the y and z couples. S5-S6 = (0; -h1, 0, -c) adds the x couple; S7-S6 and S4-S5 are
    # z couples. Span = {x-axis, y-axis, all couples}: order 5 (the seed's basis S1b..S5b).
    # Reciprocal (f; m): f . v = 0 for all couples v -> f = 0; m . x = m . y = 0 -> m || z.
    res = us.platform_mobility([seed_delta_limb_local()])
    lb = res.limbs[0]
    assert lb.motion.order == 5
    assert lb.motion.translations == 3 and lb.motion.rotations == 2
    assert lb.constraint.order == 1
    (w,) = lb.constraint.basis
    assert np.linalg.norm(w[:3]) < 1e-9 * np.linalg.norm(w[3:])  # a couple ...
    assert parallel(w[3:], Z)  # ... along the limb z-axis: Sr = (0 0 0; 0 0 1)
    assert lb.constraint.contains(us.couple(Z))
    for k in range(3):
        assert lb.motion.contains(us.couple(np.eye(3)[k]))


def delta_limb_frames(beta):
    """Limb frames at 120 deg: x = t_i (R1..R3), y = cos(b) e_z + sin(b) r_i (R4..R7 axes),
    z = x cross y = cos(b) r_i - sin(b) e_z; origin on the platform at 0.06 r_i."""
    frames = []
    for th in THETAS:
        x = tangent(th)
        y = np.cos(beta) * Z + np.sin(beta) * radial(th)
        z = np.cross(x, y)
        frames.append((np.column_stack([x, y, z]), 0.06 * radial(th)))
    return frames


def seed_delta_limbs(beta):
    local = as_rows(seed_delta_limb_local())
    return [move(local, rot, p) for rot, p in delta_limb_frames(beta)]


def test_seed_delta_platform_is_3t():
    # Three limb constraint couples along z_i = cos(b) r_i - sin(b) e_z. det[z1 z2 z3] =
    # -sin(b) cos(b)^2 det[[cos th_i, sin th_i, 1]] != 0 for b = 0.6: independent, so the
    # platform constraint is all three couples (order 3, no redundancy) and the platform motion
    # is reciprocal to all couples: w . m = 0 for all m -> w = 0, the three translations (3T).
    frames = delta_limb_frames(0.6)
    res = us.platform_mobility(seed_delta_limbs(0.6))
    assert [lb.motion.order for lb in res.limbs] == [5, 5, 5]
    assert [lb.constraint.order for lb in res.limbs] == [1, 1, 1]
    for lb, (rot, _) in zip(res.limbs, frames, strict=True):
        assert lb.constraint.contains(us.couple(rot[:, 2]))
    assert res.constraint_order == 3
    assert res.platform_constraint.translations == 3  # three pure moments
    assert res.redundant_constraints == 0
    assert (res.dof, res.translations, res.rotations) == (3, 3, 0)
    assert res.motion_type == "3T0R"
    assert res.lie_closed  # translations commute
    for k in range(3):
        assert res.platform_motion.contains(us.couple(np.eye(3)[k]))
    # Screw level: each limb is a serial chain of 7 joints whose screws span 5, so each has
    # 7 - 5 = 2 joint-rate freedoms that leave the platform still: idle 6, mechanism 3 + 6 = 9.
    assert (res.mechanism, res.idle) == (9, 6)
    assert res.grubler_kutzbach is None


def test_seed_delta_with_horizontal_limb_z_axes_loses_a_constraint():
    # beta = 0: z_i = r_i, all horizontal -> the three couples span only the horizontal plane
    # (order 2, 1 redundant); the motion gains the rotation about the normal e_z: 3T1R.
    res = us.platform_mobility(seed_delta_limbs(0.0))
    assert res.constraint_order == 2
    assert res.redundant_constraints == 1
    assert (res.dof, res.translations, res.rotations) == (4, 3, 1)
    assert res.platform_motion.contains(us.line(Z, (0.3, -0.1, 0.2)))
    assert not res.platform_motion.contains(us.line(X, O3))


# ---------------------------------------------------------------------------
# 3-RPS (seed Examples 7, 9, 10) built analytically
# ---------------------------------------------------------------------------

RB, RP, HH = 0.3, 0.15, 0.35


def rps_limb(i, s_centre):
    """R along t_i through B_i = rb r_i, P couple along S_i - B_i, S = 3 lines through S_i."""
    th = THETAS[i]
    b = RB * radial(th)
    s = np.asarray(s_centre, dtype=float)
    return as_rows([us.line(tangent(th), b), us.couple(s - b),
                    us.line(X, s), us.line(Y, s), us.line(Z, s)])


def rps_generic_centres():
    return [RP * radial(th) + HH * Z for th in THETAS]


def rps_flipped_centres(phi):
    """S_i = 2 rp cos(th_i - phi) r_i + h e_z: all constraint forces meet at Q (docstring of
    test_3rps_constraint_singularity_upside_down)."""
    return [2 * RP * np.cos(th - phi) * radial(th) + HH * Z for th in THETAS]


def rps_limbs(centres):
    return [rps_limb(i, s) for i, s in enumerate(centres)]


def test_3rps_limb_constraint_is_the_force_through_s_parallel_to_r():
    # The force (t_i; S_i x t_i) is reciprocal to: the R line (parallel lines meet at
    # infinity), the P couple (t_i . (S_i - B_i) = 0 since S_i . t_i = B_i . t_i = 0) and the
    # three lines through S_i (they intersect it). The R-P-S limb has 5 independent screws, so
    # the constraint is exactly that one force.
    centres = rps_generic_centres()
    res = us.platform_mobility(rps_limbs(centres))
    for i, lb in enumerate(res.limbs):
        assert lb.motion.order == 5 and lb.constraint.order == 1
        t = tangent(THETAS[i])
        assert lb.constraint.contains(us.line(t, centres[i]))
        (w,) = lb.constraint.basis
        assert parallel(w[:3], t)
        np.testing.assert_allclose(w[3:], np.cross(centres[i], w[:3]), atol=1e-12)


def test_3rps_generic_is_3dof_1t2r_not_lie_closed():
    # The three forces lie in the plane z = h and are tangent to the circle of radius rp: not
    # concurrent, so they span the plane's line field (order 3). Its reciprocal: the lines in
    # that plane (2 rotation directions) and the couple along its normal e_z: 1T2R.
    # Not Lie closed: rotations about x and y lines through (0, 0, h) bracket to the rotation
    # about the z-line through that point, which is not in the system.
    res = us.platform_mobility(rps_limbs(rps_generic_centres()))
    assert res.constraint_order == 3
    assert res.redundant_constraints == 0
    assert (res.dof, res.translations, res.rotations) == (3, 1, 2)
    assert res.motion_type == "1T2R"
    assert res.lie_closed is False
    pm = res.platform_motion
    assert pm.contains(us.couple(Z))
    assert pm.contains(us.line(X, (0, 0, HH)))
    assert pm.contains(us.line((1, 2, 0), (0.1, -0.3, HH)))
    assert not pm.contains(us.line(Z, (0, 0, HH)))
    assert not pm.contains(us.couple(X))


def test_3rps_with_p_locked_is_rigid():
    # Locking P, each R-S limb is a 4-system; its constraint 2-system is the force above plus
    # the force along the leg line B_i S_i (it meets the R axis at B_i and passes through S_i).
    # Those six lines are independent (numpy determinant below), so locked DOF = 6 - 6 = 0.
    centres = rps_generic_centres()
    lines = []
    for i, s in enumerate(centres):
        b = RB * radial(THETAS[i])
        lines += [lvec(tangent(THETAS[i]), s), lvec(s - b, b)]
    assert abs(np.linalg.det(np.array(lines))) > 1e-4
    res = us.platform_mobility(rps_limbs(centres), actuated=[[1], [1], [1]])
    assert res.locked_dof == 0
    assert res.actuated == ((1,), (1,), (1,))
    assert res.dof == 3


@pytest.mark.parametrize("phi", [0.0, 0.3, -1.1])
def test_3rps_constraint_singularity_upside_down(phi):
    # Seed Example 10 (Zlatanov's CS). Force i passes through S_i along t_i (horizontal, at
    # height h). With S_i . t_i = 0 (S_i in the vertical plane through B_i normal to t_i) and
    # S_i = 2 rp cos(th_i - phi) r_i + h e_z, Q = (2 rp cos phi, 2 rp sin phi, h) gives
    # (Q - S_i) . r_i = 2 rp [cos(phi - th_i) - cos(th_i - phi)] = 0, so Q - S_i || t_i: the
    # three forces are concurrent at Q and coplanar (z = h), a planar pencil of order 2.
    # The S_i lie on the circle of diameter OQ (Thales): centre c = rp (cos phi, sin phi),
    # S_i - c = rp (cos(2 th_i - phi), sin(2 th_i - phi)): angles -phi, 240 - phi, 120 - phi,
    # an equilateral triangle of circumradius rp with reversed orientation (platform flipped).
    # Reciprocal of the pencil (order 4): the lines through Q (meet every pencil line), the
    # lines in the plane z = h (coplanar with them) and the couple along e_z (only couple
    # normal to every pencil direction): 1 translation, 3 rotation directions: 1T3R, DOF 4.
    centres = rps_flipped_centres(phi)
    q = np.array([2 * RP * np.cos(phi), 2 * RP * np.sin(phi), HH])
    for i, s in enumerate(centres):
        assert abs(s @ tangent(THETAS[i])) < 1e-15
        assert np.linalg.norm(np.cross(q - s, tangent(THETAS[i]))) < 1e-12
    sides = [np.linalg.norm(centres[i] - centres[(i + 1) % 3]) for i in range(3)]
    np.testing.assert_allclose(sides, np.sqrt(3) * RP, rtol=1e-12)
    gen = rps_generic_centres()

    def area(p):
        return np.cross(p[1] - p[0], p[2] - p[0])[2]

    assert area(centres) * area(gen) < 0  # reversed orientation

    res = us.platform_mobility(rps_limbs(centres))
    assert [lb.constraint.order for lb in res.limbs] == [1, 1, 1]
    assert res.constraint_order == 2
    assert res.redundant_constraints == 1
    assert (res.dof, res.translations, res.rotations) == (4, 1, 3)
    pm = res.platform_motion
    assert pm.contains(us.line(Z, q))
    assert pm.contains(us.line((1, 2, 3), q))
    assert pm.contains(us.line(X, (0.0, 5.0, HH)))
    assert pm.contains(us.couple(Z))
    assert not pm.contains(us.couple(X))
    assert not pm.contains(us.line(Z, q + np.array([0.1, 0.0, 0.0])))
    # The generic (non-flipped) pose of the same limbs: order 3, DOF 3.
    res_gen = us.platform_mobility(rps_limbs(gen))
    assert (res_gen.constraint_order, res_gen.dof) == (3, 3)


# ---------------------------------------------------------------------------
# 3-UPU (seed Example 5) built analytically
# ---------------------------------------------------------------------------

URB, URP, UH = 0.3, 0.15, 0.3


def upu_limbs():
    """Base U at B_i: z then t_i; P along A_i - B_i; platform U at A_i: t_i then z."""
    limbs = []
    for th in THETAS:
        b, a = URB * radial(th), URP * radial(th) + UH * Z
        limbs.append(as_rows([us.line(Z, b), us.line(tangent(th), b), us.couple(a - b),
                              us.line(tangent(th), a), us.line(Z, a)]))
    return limbs


def test_3upu_is_4dof_3t1r_about_z_and_underactuated():
    # Each U plane is span(t_i, z); the limb's 5 screws (2 z lines, 2 t_i lines, the leg
    # couple, which has a radial part since rp != rb) are independent. No line meets all four
    # axes and is normal to the leg, so the constraint is the couple along r_i (normal to both
    # U planes: r_i . z = r_i . t_i = 0). The three couples are horizontal: order 2, 1 redundant.
    # Motion: all couples (3T) and lines of direction normal to every r_i, i.e. along z (1R).
    # Lie closed (Schoenflies). Locked P: per limb the couple r_i plus the force along the leg
    # (it meets the four U axes); a twist (w e_z; v) is reciprocal to the couples, and to the
    # three legs by 3 equations in 4 unknowns: locked DOF = 1 (generic).
    res = us.platform_mobility(upu_limbs(), actuated=[[2], [2], [2]])
    for i, lb in enumerate(res.limbs):
        assert lb.motion.order == 5 and lb.constraint.order == 1
        assert lb.constraint.contains(us.couple(radial(THETAS[i])))
    assert res.constraint_order == 2
    assert res.redundant_constraints == 1
    assert (res.dof, res.translations, res.rotations) == (4, 3, 1)
    assert res.motion_type == "3T1R"
    assert res.lie_closed is True
    assert res.platform_motion.contains(us.line(Z, (0.02, -0.4, 1.0)))
    assert not res.platform_motion.contains(us.line(X, (0, 0, UH)))
    assert res.locked_dof == 1


# ---------------------------------------------------------------------------
# Invariance under rigid motions and a change of length unit
# ---------------------------------------------------------------------------


def random_motions(n, seed):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        rot = rodrigues(rng.normal(size=3), rng.uniform(-np.pi, np.pi))
        yield rot, rng.uniform(-3.0, 3.0, size=3)


CASES = {
    # (limb screws, actuated, expected summary: dof, T, R, constraint order, redundant,
    #  limb motion orders, limb constraint orders, lie closed, locked dof, mechanism, idle),
    # derived above; every limb has 5 joints and motion order 5, so idle 0, mechanism = dof.
    "3rps": (lambda: rps_limbs(rps_generic_centres()), [[1], [1], [1]],
             (3, 1, 2, 3, 0, (5, 5, 5), (1, 1, 1), False, 0, 3, 0)),
    # CS 4-system = rotations about lines through Q (+) the couple e_z (a line in the plane
    # z = h is a line through Q plus a z couple); [x-line through Q, couple z] = couple
    # x cross z = -y, not in it: not Lie closed.
    "3rps-cs": (lambda: rps_limbs(rps_flipped_centres(0.3)), None,
                (4, 1, 3, 2, 1, (5, 5, 5), (1, 1, 1), False, None, 4, 0)),
    "3upu": (upu_limbs, [[2], [2], [2]],
             (4, 3, 1, 2, 1, (5, 5, 5), (1, 1, 1), True, 1, 4, 0)),
}


def _check(summ, expected):
    assert tuple(summ) == tuple(expected)


@pytest.mark.parametrize("case", sorted(CASES))
def test_screw_level_mobility_is_invariant_under_rigid_motions(case):
    build, act, expected = CASES[case]
    limbs = build()
    _check(summary(us.platform_mobility(limbs, actuated=act)), expected)
    for rot, p in random_motions(50, seed=7):
        moved = [move(lb, rot, p) for lb in limbs]
        _check(summary(us.platform_mobility(moved, actuated=act)), expected)


@pytest.mark.parametrize("case", sorted(CASES))
def test_screw_level_mobility_is_invariant_under_millimetres(case):
    build, act, expected = CASES[case]
    limbs = build()
    _check(summary(us.platform_mobility([to_mm(lb) for lb in limbs], actuated=act)), expected)
    # and moved by a random rigid motion expressed in millimetres
    for rot, p in random_motions(10, seed=11):
        moved = [to_mm(move(lb, rot, p)) for lb in limbs]
        _check(summary(us.platform_mobility(moved, actuated=act)), expected)
    # with the characteristic length given explicitly (1 m = 1000 mm)
    mm = [to_mm(lb) for lb in limbs]
    _check(summary(us.platform_mobility(mm, actuated=act, length=1000.0)), expected)


@pytest.mark.parametrize("case", sorted(CASES))
def test_screw_level_mobility_far_from_the_origin_with_explicit_frame(case):
    # The same limbs translated 10 km (pure translation), with the mechanism's own frame
    # (length 0.3 m, centre at the translated origin): nothing changes.
    build, act, expected = CASES[case]
    p = np.array([6000.0, -8000.0, 0.0])
    moved = [move(lb, np.eye(3), p) for lb in build()]
    _check(summary(us.platform_mobility(moved, actuated=act, length=0.3, centre=p)), expected)


@pytest.mark.parametrize("case", sorted(CASES))
@pytest.mark.parametrize("distance", [1e4, 1e6])
def test_screw_level_mobility_far_from_the_origin_default_frame(case, distance):
    # The same limbs moved by a rotation and a translation of 10 km / 1000 km with the default
    # (screw-derived) frame: unchanged (README: "moved far from the origin, gives the same
    # orders"). Translation invariance of screw systems: s' = R s, s0' = R s0 + p x R s
    # preserves spans, reciprocity and couples.
    build, act, expected = CASES[case]
    for rot, p in random_motions(5, seed=13):
        p = distance * p / np.linalg.norm(p)
        moved = [move(lb, rot, p) for lb in build()]
        _check(summary(us.platform_mobility(moved, actuated=act)), expected)


def test_screw_level_seed_delta_is_invariant():
    limbs = seed_delta_limbs(0.6)
    for rot, p in random_motions(50, seed=3):
        res = us.platform_mobility([to_mm(move(lb, rot, p)) for lb in limbs])
        assert (res.dof, res.translations, res.constraint_order) == (3, 3, 3)


# ---------------------------------------------------------------------------
# platform_mobility argument checks
# ---------------------------------------------------------------------------


def test_platform_mobility_rejects_bad_input():
    with pytest.raises(us.UsageError):
        us.platform_mobility([])
    with pytest.raises(us.UsageError):
        us.platform_mobility(upu_limbs(), actuated=[[2], [2]])
    with pytest.raises(us.UsageError):
        us.platform_mobility(upu_limbs(), actuated=[[5], [2], [2]])
    with pytest.raises(us.ScrewError):
        us.platform_mobility([np.zeros((2, 5))])
    bad = upu_limbs()
    bad[0] = bad[0].copy()
    bad[0][0, 0] = np.nan
    with pytest.raises(us.ScrewError):
        us.platform_mobility(bad)


def test_a_fully_actuated_limb_locks_to_the_zero_system():
    # A limb whose every joint is actuated is rigid when locked: its locked constraint is all
    # six wrenches, so the platform is locked (DOF 0).
    limbs = upu_limbs()
    res = us.platform_mobility(limbs, actuated=[[0, 1, 2, 3, 4], [], []])
    assert res.locked_dof == 0


def test_single_serial_limb_with_six_independent_screws_is_6dof():
    # A 3-RPS limb (5-system, constraint f = (y; S x y), S = (0.15, 0, 0.35)) plus the x line L
    # through r = (0, 0.7, -0.2): L = (x; 0, -0.2, -0.7), S x y = (-0.35, 0, 0.15), so
    # f o L = y . (0, -0.2, -0.7) + x . (-0.35, 0, 0.15) = -0.55 != 0: L is outside the
    # 5-system and the six span everything: DOF 6, constraint order 0, 3T3R.
    limb = np.vstack([rps_limb(0, rps_generic_centres()[0]), lvec(X, (0.0, 0.7, -0.2))])
    res = us.platform_mobility([limb])
    assert (res.dof, res.constraint_order, res.motion_type) == (6, 0, "3T3R")


# ---------------------------------------------------------------------------
# Mechanism (total first-order) mobility and idle freedoms from the screws alone
# ---------------------------------------------------------------------------
#
# Limb i has joint screws S_i (n_i x 6, rows) and rates th_i; the limbs hold one platform
# twist t when S_i^T th_i = t for every i. The solutions (th_1..th_k) number
#   dim(M_1 n ... n M_k) + sum_i (n_i - rank S_i)
# (t ranges over the platform motion system; each th_i is then fixed up to ker S_i^T).
# `stacked_nullity` below is a separate numeric model: the null space of the whole linear
# system in (t, th_1, .., th_k), by one SVD (lengths here are ~0.1-1, so no scaling needed).


def stacked_nullity(limbs):
    limbs = [np.asarray(lb, dtype=float) for lb in limbs]
    n = [lb.shape[0] for lb in limbs]
    a = np.zeros((6 * len(limbs), 6 + sum(n)))
    col = 6
    for i, lb in enumerate(limbs):
        a[6 * i: 6 * i + 6, :6] = -np.eye(6)
        a[6 * i: 6 * i + 6, col: col + n[i]] = lb.T
        col += n[i]
    sv = np.linalg.svd(a, compute_uv=False)
    return a.shape[1] - int(np.sum(sv > 1e-9 * sv[0]))


def sps_limbs():
    """A Gough-Stewart 6-SPS: S = three lines through B_i, P = couple along P_i - B_i,
    S = three lines through P_i (pairs of base and platform points, 0.5 m and 0.3 m radii)."""
    limbs = []
    for k in range(6):
        b = 0.5 * radial(np.radians(60.0 * (k // 2) * 2 + (-10.0 if k % 2 else 10.0)))
        p = 0.3 * radial(np.radians(60.0 * ((k + 1) // 2) * 2 - 60.0
                                    + (10.0 if k % 2 else -10.0))) + 0.6 * Z
        limbs.append(np.vstack([lvec(X, b), lvec(Y, b), lvec(Z, b), cvec(p - b),
                                lvec(X, p), lvec(Y, p), lvec(Z, p)]))
    return limbs


def test_6sps_has_12_freedoms_6_of_them_idle_leg_spins():
    # Each leg: the lines through B span the rotations about B (3); a line through P minus
    # the parallel line through B is the couple (P - B) x s: the two couples normal to the leg
    # d = P - B; the P joint adds the couple along d: rank 6 of 7 screws. The line along d
    # through B and the one through P are the same line, so that rate combination (the leg
    # spinning about its S-S line) moves nothing: n - rank = 1 per leg. The six limbs each
    # allow every twist: platform 6 (3T3R), mechanism 6 + 6 = 12, idle 6.
    limbs = sps_limbs()
    res = us.platform_mobility(limbs)
    assert [lb.motion.order for lb in res.limbs] == [6] * 6
    assert (res.dof, res.motion_type) == (6, "3T3R")
    assert (res.mechanism, res.idle) == (12, 6)
    assert stacked_nullity(limbs) == 12


def test_3rps_at_the_reference_has_no_idle_freedom():
    # Each R-P-S limb: 5 screws, motion order 5 (test above): no idle rate; platform 3
    # (1T2R): mechanism 3.
    limbs = rps_limbs(rps_generic_centres())
    res = us.platform_mobility(limbs)
    assert (res.dof, res.mechanism, res.idle) == (3, 3, 0)
    assert stacked_nullity(limbs) == 3


def tsai_upu_limbs(offset=(0.0, 0.0, 0.0)):
    """Tsai's translational 3-UPU: per leg B_i = 0.3 r_i, A_i = 0.15 r_i + 0.3 e_z + offset,
    d = A - B. Base U: t_i (tangent, fixed in the base) then u_i = t_i x d / |t_i x d| (normal to
    t_i and to the leg); P: couple along d; platform U: u_i then t_i through A_i (inner axes
    parallel, outer axes parallel)."""
    limbs = []
    for th in THETAS:
        b = 0.3 * radial(th)
        a = 0.15 * radial(th) + 0.3 * Z + np.asarray(offset, dtype=float)
        t = tangent(th)
        u = np.cross(t, a - b)
        limbs.append(np.vstack([lvec(t, b), lvec(u, b), cvec(a - b), lvec(u, a), lvec(t, a)]))
    return limbs


@pytest.mark.parametrize("offset", [(0.0, 0.0, 0.0), (0.04, -0.03, 0.05)])
def test_tsai_3upu_is_3t_with_no_idle_freedom(offset):
    # Per leg: lines t through B and A differ by the couple d x t, lines u by d x u, and the P
    # couple d; t, u, d are independent (u is normal to t and d; t is not along d), so with
    # the directions t, u the 5 screws are independent: motion order 5, no idle rate. The
    # constraint is the couple m with m . t = m . u = 0 (reciprocal to the four lines; any
    # couple is reciprocal to the P couple): m = t x u. The three m_i are independent here, so
    # the platform constraint is every couple and the motion the three translations (3T):
    # platform 3, mechanism 3, idle 0.
    limbs = tsai_upu_limbs(offset)
    res = us.platform_mobility(limbs)
    assert [lb.motion.order for lb in res.limbs] == [5, 5, 5]
    assert (res.dof, res.motion_type) == (3, "3T0R")
    assert (res.mechanism, res.idle) == (3, 0)
    assert stacked_nullity(limbs) == 3


def test_a_7r_serial_limb_has_one_idle_self_motion():
    # Seven revolute lines: x, y, z through O (the rotations about O); the x line through
    # (0, 1, 0), the y line through (0, 0, 1) and the z line through (1, 0, 0), which minus
    # the parallel line through O give the couples y x x = -z, z x y = -x, x x z = -y: the six
    # span every twist; a seventh line is then dependent. One rate combination leaves the
    # platform still (the self-motion): platform 6, mechanism 7, idle 1.
    limb = np.vstack([lvec(X, O3), lvec(Y, O3), lvec(Z, O3), lvec(X, Y), lvec(Y, Z),
                      lvec(Z, X), lvec((1.0, 1.0, 1.0), (0.2, 0.3, 0.0))])
    res = us.platform_mobility([limb])
    assert (res.dof, res.mechanism, res.idle) == (6, 7, 1)
    assert stacked_nullity([limb]) == 7


def planar_3rrr_limbs():
    """A planar 3-RRR as spatial screws: three lines along e_z through A_i (base), B_i
    (elbow), C_i (platform), all in the plane z = 0 and not collinear."""
    limbs = []
    for th in THETAS:
        a = 0.5 * radial(th)
        bb = 0.5 * radial(th) + 0.3 * radial(th + 1.2)
        c = 0.15 * radial(th + np.pi)
        limbs.append(np.vstack([lvec(Z, a), lvec(Z, bb), lvec(Z, c)]))
    return limbs


def test_planar_3rrr_as_spatial_screws_is_planar_3_with_no_idle_freedom():
    # Per limb: the z line through A, and the differences (z line through B or C) - (z line
    # through A) = the couples (B - A) x z, (C - A) x z, independent in the xy plane since A,
    # B, C are not collinear: the planar system (z rotations, xy translations), order 3 = 3
    # joints, no idle rate. The three limbs share that system, so the platform has it: 3
    # (2T1R); constraint order 3 (z forces, xy couples), 9 - 3 = 6 redundant; mechanism 3.
    limbs = planar_3rrr_limbs()
    res = us.platform_mobility(limbs)
    assert [lb.motion.order for lb in res.limbs] == [3, 3, 3]
    assert (res.dof, res.motion_type, res.redundant_constraints) == (3, "2T1R", 6)
    assert (res.mechanism, res.idle) == (3, 0)
    assert stacked_nullity(limbs) == 3


@pytest.mark.parametrize("build, expected", [(sps_limbs, (6, 12, 6)),
                                             (planar_3rrr_limbs, (3, 3, 0))])
def test_mechanism_mobility_is_invariant_under_motion_and_millimetres(build, expected):
    for rot, p in random_motions(10, seed=17):
        moved = [to_mm(move(lb, rot, 100.0 * p)) for lb in build()]
        res = us.platform_mobility(moved)
        assert (res.dof, res.mechanism, res.idle) == expected


# ---------------------------------------------------------------------------
# Lie bracket (hand-computed) and Lie closure
# ---------------------------------------------------------------------------


def test_lie_bracket_of_rotations_about_intersecting_axes():
    # [(a; P x a), (b; P x b)] = (a x b ; a x (P x b) - b x (P x a))
    #                          = (a x b ; a (b.P) - b (a.P)) = (a x b ; P x (a x b)):
    # the rotation about the normal a x b through the intersection point P.
    p = np.array([0.3, -0.2, 0.5])
    br = us.lie_bracket(lvec(X, p), lvec(Y, p))
    np.testing.assert_allclose(br, lvec(Z, p), atol=1e-15)
    np.testing.assert_allclose(br, [0, 0, 1, p[1], -p[0], 0], atol=1e-15)
    a, b = np.array([1.0, 2.0, -1.0]), np.array([0.5, -1.0, 3.0])
    br = us.lie_bracket(np.r_[a, np.cross(p, a)], np.r_[b, np.cross(p, b)])
    np.testing.assert_allclose(br, np.r_[np.cross(a, b), np.cross(p, np.cross(a, b))],
                               atol=1e-14)


def test_lie_bracket_of_rotation_and_translation():
    # [(w; P x w), (0; u)] = (0 ; w x u): a translation along w x u (u normal to w); a
    # translation along the axis commutes with the rotation.
    p = np.array([1.0, 2.0, 3.0])
    br = us.lie_bracket(lvec(Z, p), cvec(X))
    np.testing.assert_allclose(br, cvec(Y), atol=1e-15)
    np.testing.assert_allclose(us.lie_bracket(lvec(Z, p), cvec(Z)), np.zeros(6), atol=1e-15)
    np.testing.assert_allclose(us.lie_bracket(cvec(X), cvec(Y)), np.zeros(6), atol=1e-15)


def test_lie_bracket_is_antisymmetric_and_vectorised():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(4, 6)), rng.normal(size=(4, 6))
    np.testing.assert_allclose(us.lie_bracket(a, b), -us.lie_bracket(b, a), atol=1e-14)
    for k in range(4):
        np.testing.assert_allclose(us.lie_bracket(a, b)[k], us.lie_bracket(a[k], b[k]))
    np.testing.assert_allclose(us.lie_bracket(a[0], a[0]), np.zeros(6), atol=1e-15)
    # Jacobi identity
    c = rng.normal(size=6)
    lb = us.lie_bracket
    jac = lb(a[0], lb(b[0], c)) + lb(b[0], lb(c, a[0])) + lb(c, lb(a[0], b[0]))
    np.testing.assert_allclose(jac, np.zeros(6), atol=1e-12)


P0 = np.array([0.2, -0.1, 0.4])

LIE_CLOSED = {
    # translations: brackets vanish
    "3T": [cvec(X), cvec(Y), cvec(Z)],
    # spherical: rotations about lines through P0 bracket to rotations through P0
    "spherical": [lvec(X, P0), lvec(Y, P0), lvec(Z, P0)],
    # Schoenflies: [z-rotation, couple u] = couple z x u (horizontal), couples commute
    "Schoenflies 3T1R": [cvec(X), cvec(Y), cvec(Z), lvec(Z, P0)],
    # planar: [z-rotation, in-plane couple] = in-plane couple
    "planar 2T1R": [cvec(X), cvec(Y), lvec(Z, P0)],
    # cylinder: rotation and translation along one axis commute
    "cylindrical": [lvec(Z, P0), cvec(Z)],
    "all": list(np.eye(6)),
}

NOT_CLOSED = {
    # 3-RPS 1T2R: lines in the plane z = h plus the normal couple. [x-line, y-line] through the
    # same point of the plane is the z-line through it, not in the system.
    "3-RPS 1T2R": [lvec(X, (0, 0, 0.35)), lvec(Y, (0, 0, 0.35)), cvec(Z)],
    # two intersecting rotations: the bracket is the third rotation through the point
    "two rotations through a point": [lvec(X, P0), lvec(Y, P0)],
    # two parallel rotations (z through 0 and through X): span holds the couple along
    # (X x z) = -Y only; the bracket z x (X x z) - 0 = X is a couple along x: not in the span
    "two parallel rotations": [lvec(Z, O3), lvec(Z, X)],
    # rotation with a couple normal to it: the bracket is the third direction's couple
    "rotation + normal translation": [lvec(Z, O3), cvec(X)],
}


@pytest.mark.parametrize("name", sorted(LIE_CLOSED))
def test_lie_closed_systems(name):
    assert is_lie_closed(us.ScrewSystem(LIE_CLOSED[name])) is True


@pytest.mark.parametrize("name", sorted(NOT_CLOSED))
def test_not_lie_closed_systems(name):
    assert is_lie_closed(us.ScrewSystem(NOT_CLOSED[name])) is False


@pytest.mark.parametrize("name", sorted(LIE_CLOSED) + sorted(NOT_CLOSED))
def test_lie_closure_is_invariant_under_motion_and_units(name):
    rows = np.array((LIE_CLOSED | NOT_CLOSED)[name], dtype=float)
    expected = name in LIE_CLOSED
    for rot, p in random_motions(10, seed=5):
        moved = move(rows, rot, p)
        assert is_lie_closed(us.ScrewSystem(moved)) is expected
        assert is_lie_closed(us.ScrewSystem(to_mm(moved))) is expected
