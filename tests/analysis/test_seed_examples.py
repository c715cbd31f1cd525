"""Worked examples of Zhao, Li, Yang, Yu, Robotica 27 (2009), sections 2, 3 and 4.1.

Every expected value below was derived by hand from the paper (derivations in
comments), independently of the urdfscrew implementation.

Conventions (ray coordinates, direction first):
    line    L = (s ; r x s)          zero pitch, rotation (twist) / force (wrench)
    couple  C = (0 ; s)              infinite pitch, translation / pure moment
    screw     = (s ; r x s + h s)    pitch h
    reciprocal product a o b = a_s . b_0 + b_s . a_0
"""

from __future__ import annotations

import numpy as np
import pytest

import urdfscrew as us

# ---------------------------------------------------------------------------
# Independent helpers (pure numpy, no urdfscrew involved)
# ---------------------------------------------------------------------------

X = np.array([1.0, 0.0, 0.0])
Y = np.array([0.0, 1.0, 0.0])
Z = np.array([0.0, 0.0, 1.0])
ORG = np.zeros(3)


def lvec(s, r):
    """Line vector with direction s through point r: (s ; r x s)."""
    s = np.asarray(s, dtype=float)
    r = np.asarray(r, dtype=float)
    return np.concatenate([s, np.cross(r, s)])


def cvec(s):
    """Couple vector (0 ; s)."""
    return np.concatenate([np.zeros(3), np.asarray(s, dtype=float)])


def rp(a, b):
    """Reciprocal product a o b = a_s . b_0 + b_s . a_0."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return float(a[:3] @ b[3:] + b[:3] @ a[3:])


def rank(rows, rtol=1e-9, ref=None):
    """Numerical rank; threshold rtol * ref (ref defaults to the largest singular value)."""
    rows = np.atleast_2d(np.asarray(rows, dtype=float))
    if rows.size == 0:
        return 0
    sv = np.linalg.svd(rows, compute_uv=False)
    ref = sv[0] if ref is None else ref
    if sv.size == 0 or ref == 0.0:
        return 0
    return int(np.sum(sv > rtol * ref))


def same_span(a_rows, b_rows):
    a = np.atleast_2d(np.asarray(a_rows, dtype=float)).reshape(-1, 6)
    b = np.atleast_2d(np.asarray(b_rows, dtype=float)).reshape(-1, 6)
    ra, rb = rank(a), rank(b)
    return ra == rb == rank(np.vstack([a, b]))


def proportional(u, v, tol=1e-8):
    """True if 6-vectors u and v are parallel (u = t v, t != 0)."""
    u = np.asarray(u, dtype=float)
    v = np.asarray(v, dtype=float)
    return rank(np.vstack([u, v]), rtol=tol) == 1


def my_kind(vec, tol=1e-8):
    """Classify a 6-vector by my own rule: couple if s = 0, line if s . s0 = 0."""
    s, s0 = vec[:3], vec[3:]
    scale = max(np.linalg.norm(s), np.linalg.norm(s0))
    if np.linalg.norm(s) <= tol * scale:
        return "couple"
    pitch = (s @ s0) / (s @ s)
    return (
        "line" if abs(pitch) <= tol * max(1.0, np.linalg.norm(s0) / np.linalg.norm(s)) else "screw"
    )


def system(rows):
    return us.ScrewSystem(np.asarray(rows, dtype=float))


def assert_reciprocal_to_all(rows_a, rows_b, tol=1e-9):
    for a in rows_a:
        for b in rows_b:
            assert abs(rp(a, b)) < tol * max(1.0, np.linalg.norm(a) * np.linalg.norm(b))


def check_interpretable(S, n_couples, n_lines, n_general=0):
    """interpretable_basis(): right numbers of couples/lines, couples first, spans S."""
    basis = S.interpretable_basis()
    assert isinstance(basis, tuple)
    assert len(basis) == S.order
    vecs = [np.asarray(b.vector, dtype=float) for b in basis]
    kinds = [my_kind(v) for v in vecs]
    assert [b.kind for b in basis] == kinds
    assert kinds.count("couple") == n_couples
    assert kinds.count("line") == n_lines
    assert kinds.count("screw") == n_general
    # couples first, then lines, then general screws
    order_key = {"couple": 0, "line": 1, "screw": 2}
    assert [order_key[k] for k in kinds] == sorted(order_key[k] for k in kinds)
    if S.order:
        assert S == us.ScrewSystem(np.array(vecs))
        assert same_span(vecs, S.basis)
        for v in vecs:
            assert S.contains(v)
    return basis, vecs


# ---------------------------------------------------------------------------
# 3.1 Kinematic pairs
# ---------------------------------------------------------------------------


def test_revolute_paper_coordinates_reciprocal_basis():
    # 3.1.1, Fig. 1: S = (1 0 0; 0 0 0), axis x through the origin.
    # Wrench (f; m): S o W = (1,0,0).m + f.0 = m_x  => reciprocal iff m_x = 0.
    # Printed basis Sr1..Sr5: three forces through ORG (m = 0) and couples y, z.
    R = us.pairs.revolute(X, ORG)
    assert R.motion == system([[1, 0, 0, 0, 0, 0]])
    paper_sr = np.array(
        [
            [1, 0, 0, 0, 0, 0],
            [0, 1, 0, 0, 0, 0],
            [0, 0, 1, 0, 0, 0],
            [0, 0, 0, 0, 1, 0],
            [0, 0, 0, 0, 0, 1],
        ],
        dtype=float,
    )
    assert_reciprocal_to_all(paper_sr, [[1, 0, 0, 0, 0, 0]])
    assert R.constraint.order == 5
    assert R.constraint == system(paper_sr)


AX_A = np.array([1.0, 2.0, -2.0]) / 3.0  # a unit axis, not along a frame axis
PT_P = np.array([0.4, -1.3, 2.2])
# two unit vectors perpendicular to AX_A: u1 = (2,1,2)/3 (1*2+2*1-2*2=0), u2 = a x u1
U1 = np.array([2.0, 1.0, 2.0]) / 3.0
U2 = np.cross(AX_A, U1)


def test_revolute_constraint_order_and_geometric_screws():
    R = us.pairs.revolute(AX_A, PT_P)
    assert R.motion.order == 1
    assert R.constraint.order == 5
    c = R.constraint
    # Observation 1: forces coplanar with the axis.
    assert c.contains(lvec(AX_A, PT_P + 3.0 * U1))  # parallel to the axis
    assert c.contains(lvec([0.3, -0.7, 1.1], PT_P))  # through a point of the axis
    assert c.contains(lvec(U2 + 0.5 * U1, PT_P + 2.5 * AX_A))  # meets axis elsewhere
    # Observation 3: couples perpendicular to the axis.
    assert c.contains(cvec(U1))
    assert c.contains(cvec(U2))
    # Not reciprocal: couple along the axis (s.s = 1), a skew force.
    assert not c.contains(cvec(AX_A))
    # line along U2 through P + U1: distance 1 from the axis, angle 90 deg => |o| = 1
    assert not c.contains(lvec(U2, PT_P + U1))


def test_prismatic_constraint_order_and_geometric_screws():
    # 3.1.2: motion = couple along a. Any moment is reciprocal (obs. 2); forces
    # perpendicular to a anywhere (obs. 3: L o C = s_l . a).
    P = us.pairs.prismatic(AX_A)
    assert P.motion == system([cvec(AX_A)])
    c = P.constraint
    assert c.order == 5
    for v in (X, Y, Z, AX_A):
        assert c.contains(cvec(v))
    assert c.contains(lvec(U1, [5.0, -3.0, 7.0]))
    assert c.contains(lvec(U2, [-2.0, 1.0, 0.5]))
    assert not c.contains(lvec(AX_A, ORG))


def test_cylindrical_constraint_order_and_geometric_screws():
    # 3.1.3: line + couple along a. Forces: perpendicular to a (obs. 3) and meeting
    # the axis (obs. 1) -> planar pencils; moments perpendicular to a.
    C = us.pairs.cylindrical(AX_A, PT_P)
    assert C.motion == system([lvec(AX_A, PT_P), cvec(AX_A)])
    c = C.constraint
    assert c.order == 4
    assert c.contains(lvec(U1, PT_P))
    assert c.contains(lvec(U2 - 2 * U1, PT_P - 4.0 * AX_A))
    assert c.contains(cvec(U1))
    assert c.contains(cvec(U2))
    assert not c.contains(lvec(AX_A, PT_P))  # parallel force: not perp. to the couple
    assert not c.contains(cvec(AX_A))
    assert not c.contains(lvec(U2, PT_P + U1))  # perpendicular but skew


def test_universal_constraint_order_and_geometric_screws():
    # 3.1.4: two lines through p with directions a1, a2. Forces through p or in the
    # plane (p; a1, a2); couples perpendicular to that plane (n = a1 x a2).
    a1 = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    a2 = np.array([0.0, 0.6, 0.8])
    p = np.array([2.0, -1.0, 3.0])
    n = np.cross(a1, a2)
    U = us.pairs.universal(a1, a2, p)
    assert U.motion == system([lvec(a1, p), lvec(a2, p)])
    c = U.constraint
    assert c.order == 4
    assert c.contains(lvec([0.2, -0.9, 0.4], p))  # through the centre
    assert c.contains(lvec(n, p))
    assert c.contains(lvec(a1 - 3 * a2, p + 2 * a1 + a2))  # in the plane, not thru p
    assert c.contains(cvec(n))
    assert not c.contains(cvec(a1))
    # a line along n through p + a1 meets axis a1, but is skew to axis a2 (a1 is not in
    # span(n, a2)) at 90 deg -> not reciprocal to the a2 line
    assert not c.contains(lvec(n, p + a1))


def test_spherical_constraint_order_and_geometric_screws():
    # 3.1.5: all forces through the centre, no moments.
    p = np.array([-1.5, 0.25, 4.0])
    S = us.pairs.spherical(p)
    assert S.motion.order == 3
    assert S.motion == system([lvec(X, p), lvec(Y, p), lvec(Z, p)])
    c = S.constraint
    assert c.order == 3
    assert c.translations == 0
    assert c.contains(lvec([0.3, 0.1, -0.9], p))
    for v in (X, Y, Z):
        assert not c.contains(cvec(v))
    assert not c.contains(lvec(X, p + Y))
    # lines through p are mutually coplanar (obs. 1): the system is self-reciprocal
    assert c == S.motion


def test_planar_constraint_order_and_geometric_screws():
    # 3.1.6: two couples perpendicular to n and a line along n. Reciprocal: forces
    # along n (any line parallel to n: coplanar with the line, perp. to the couples)
    # and moments perpendicular to n.
    n = np.array([0.0, 0.6, -0.8])
    t1 = X
    t2 = np.cross(n, t1)
    E = us.pairs.planar(n)
    assert E.motion.order == 3
    assert E.motion.translations == 2
    assert E.motion.rotations == 1
    assert E.motion.contains(cvec(t1)) and E.motion.contains(cvec(t2))
    # a line along n through any point: (n; q x n) = (n; 0) + couple (q x n), q x n _|_ n
    assert E.motion.contains(lvec(n, [3.0, -2.0, 1.0]))
    c = E.constraint
    assert c.order == 3
    assert c.contains(lvec(n, [7.0, 1.0, -3.0]))
    assert c.contains(cvec(t1)) and c.contains(cvec(t2))
    assert not c.contains(cvec(n))
    assert not c.contains(lvec(t1, ORG))
    assert c.translations == 2
    assert c.rotations == 1


def test_helical_constraint_order_and_pitch_relation():
    # Helical twist T = (a; p x a + h a), |a| = 1.  A coaxial wrench of pitch h',
    # W = (a; p x a + h' a):
    #   T o W = a.(p x a + h' a) + a.(p x a + h a) = h' + h
    # so W is reciprocal iff h' = -h.  A pure force along the axis (h' = 0) gives
    # T o W = h != 0, and a couple along the axis gives a.a = 1 != 0.
    h = 0.35
    H = us.pairs.helical(AX_A, PT_P, h)
    assert H.motion.order == 1
    assert H.motion.contains(np.concatenate([AX_A, np.cross(PT_P, AX_A) + h * AX_A]))
    c = H.constraint
    assert c.order == 5
    w_minus = np.concatenate([AX_A, np.cross(PT_P, AX_A) - h * AX_A])
    w_plus = np.concatenate([AX_A, np.cross(PT_P, AX_A) + h * AX_A])
    assert c.contains(w_minus)
    assert c.contains(us.screw(AX_A, PT_P, -h))
    assert not c.contains(w_plus)
    assert not c.contains(lvec(AX_A, PT_P))
    assert not c.contains(cvec(AX_A))
    # forces perpendicular to and meeting the axis: f _|_ a, through q = p + t a:
    #   a.(q x f) + f.(p x a) = a.(p x f) - a.(p x f) = 0 ; couples _|_ a: a.m = 0
    assert c.contains(lvec(U1, PT_P + 1.7 * AX_A))
    assert c.contains(cvec(U2))
    # unlike the revolute pair, a force parallel to the axis is NOT reciprocal
    # (T o (a; q x a) = a.(p x a + h a) + a.(q x a) = h)
    assert not c.contains(lvec(AX_A, PT_P + U1))


def test_helical_with_zero_pitch_is_revolute():
    H = us.pairs.helical(AX_A, PT_P, 0.0)
    R = us.pairs.revolute(AX_A, PT_P)
    assert H.motion == R.motion
    assert H.constraint == R.constraint


@pytest.mark.parametrize(
    "make, motion_tr, motion_rot, cons_order",
    [
        (lambda: us.pairs.revolute(AX_A, PT_P), 0, 1, 5),
        (lambda: us.pairs.prismatic(AX_A), 1, 0, 5),
        (lambda: us.pairs.cylindrical(AX_A, PT_P), 1, 1, 4),
        (lambda: us.pairs.universal(X, Y, PT_P), 0, 2, 4),
        (lambda: us.pairs.spherical(PT_P), 0, 3, 3),
        (lambda: us.pairs.planar(Z), 2, 1, 3),
        (lambda: us.pairs.helical(AX_A, PT_P, 0.5), 0, 1, 5),
    ],
    ids=["R", "P", "C", "U", "S", "E", "H"],
)
def test_pair_orders_and_motion_counts(make, motion_tr, motion_rot, cons_order):
    pair = make()
    assert pair.motion.translations == motion_tr
    assert pair.motion.rotations == motion_rot
    assert pair.motion.order == motion_tr + motion_rot
    assert pair.constraint.order == cons_order
    assert pair.motion.order + pair.constraint.order == 6
    assert pair.motion.reciprocal() == pair.constraint
    assert_reciprocal_to_all(pair.motion.basis, pair.constraint.basis)


# interpretable bases of the pairs: (couples, lines, general)
#   R motion: 1 line;  constraint: couples _|_ a (2) + forces (3)
#   P motion: 1 couple; constraint: all couples (3) + 2 forces _|_ a
#   C motion: couple + line; constraint: 2 couples _|_ a + 2 forces of the pencils
#   U motion: 2 lines; constraint: couple along a1 x a2 + 3 forces through p
#   S motion: 3 lines; constraint: 3 forces through p, no couple
#   E motion: 2 couples + 1 line; constraint: 2 couples _|_ n + 1 force along n
#   H motion: only multiples of the pitch-h screw -> 1 general screw
@pytest.mark.parametrize(
    "make, motion_counts, constraint_counts",
    [
        (lambda: us.pairs.revolute(AX_A, PT_P), (0, 1, 0), (2, 3, 0)),
        (lambda: us.pairs.prismatic(AX_A), (1, 0, 0), (3, 2, 0)),
        (lambda: us.pairs.cylindrical(AX_A, PT_P), (1, 1, 0), (2, 2, 0)),
        (lambda: us.pairs.universal(X, AX_A, PT_P), (0, 2, 0), (1, 3, 0)),
        (lambda: us.pairs.spherical(PT_P), (0, 3, 0), (0, 3, 0)),
        (lambda: us.pairs.planar(AX_A), (2, 1, 0), (2, 1, 0)),
        (lambda: us.pairs.helical(AX_A, PT_P, 0.5), (0, 0, 1), None),
    ],
    ids=["R", "P", "C", "U", "S", "E", "H"],
)
def test_pair_interpretable_bases(make, motion_counts, constraint_counts):
    pair = make()
    check_interpretable(pair.motion, *motion_counts)
    if constraint_counts is not None:
        check_interpretable(pair.constraint, *constraint_counts)


def test_helical_motion_interpretable_basis_is_a_pitch_h_screw():
    h = 0.5
    pair = us.pairs.helical(AX_A, PT_P, h)
    (b,) = pair.motion.interpretable_basis()
    assert b.kind == "screw"
    assert b.pitch == pytest.approx(h)


def test_helical_constraint_interpretable_basis_has_line_couple_basis():
    # The helical constraint (a = z, p = 0 for the argument) is
    #   {(f; m) : m_z + h f_z = 0}.
    # Couples in it: f = 0, m_z = 0 -> 2 (perpendicular to the axis).
    # Lines (f; q x f) in it need (q x f)_z = -h f_z:
    #   f = x, q = 0; f = y, q = 0; f = (0,1,1), q = (-h,0,0): (q x f)_z = -h = -h f_z.
    # Their f-parts span R^3, so 2 couples + 3 lines form a basis: the spec says general
    # screws appear only where no line/couple basis exists -> (2, 3, 0).
    h = 0.5
    hz = np.concatenate([Z, h * Z])
    for v in (cvec(X), cvec(Y), lvec(X, ORG), lvec(Y, ORG), lvec([0, 1, 1], [-h, 0, 0])):
        assert abs(rp(hz, v)) < 1e-12
    pair = us.pairs.helical(AX_A, PT_P, h)
    check_interpretable(pair.constraint, 2, 3, 0)


# ---------------------------------------------------------------------------
# 3.2.1 RRR in the four Grassmann cases
# ---------------------------------------------------------------------------

# Fig. 2: three mutually perpendicular unit lines, unit common perpendiculars.
RRR_S1 = np.array([1, 0, 0, 0, 0, 0], dtype=float)
RRR_S2 = np.array([0, 1, 0, 1, 0, 0], dtype=float)
RRR_S3 = np.array([0, 0, 1, 1, -1, 0], dtype=float)
# Printed reciprocal basis, Sr3 corrected (see below).
RRR_SR1 = np.array([0, 1, 0, 0, 0, 1], dtype=float)
RRR_SR2 = np.array([1, 0, 0, 0, -1, -1], dtype=float)
RRR_SR3 = np.array([0, 0, 1, 0, 0, 0], dtype=float)
RRR_SR3_MISPRINT = np.array([0, 0, 0, 1, 0, 0], dtype=float)


def test_rrr_general_paper_lines_are_lines():
    # S2 = (y; (1,0,0)): r x y = (-r_z, 0, r_x) = (1,0,0) -> r = (0,*,-1): y-line at z=-1.
    # S3 = (z; (1,-1,0)): r x z = (r_y, -r_x, 0) = (1,-1,0) -> r = (1,1,*).
    # s . s0 = 0 for all three -> zero pitch.
    for v in (RRR_S1, RRR_S2, RRR_S3):
        assert v[:3] @ v[3:] == 0
    assert np.allclose(lvec(Y, [0, 0, -1]), RRR_S2)
    assert np.allclose(lvec(Z, [1, 1, 0]), RRR_S3)


def test_rrr_general_reciprocal_basis_by_hand():
    # Reciprocal screw (L, M, N; P, Q, R):
    #   S1 o W = (1,0,0).(P,Q,R)               = P           = 0
    #   S2 o W = (0,1,0).(P,Q,R) + (L,M,N).(1,0,0) = Q + L   = 0
    #   S3 o W = (0,0,1).(P,Q,R) + (L,M,N).(1,-1,0) = R + L - M = 0
    # Sr1 = (0 1 0; 0 0 1):  P=0; Q+L=0+0=0; R+L-M=1+0-1=0        -> reciprocal
    # Sr2 = (1 0 0; 0 -1 -1): P=0; Q+L=-1+1=0; R+L-M=-1+1-0=0      -> reciprocal
    # printed Sr3 = (0 0 0; 1 0 0): P = 1 != 0 -> NOT reciprocal to S1 (misprint);
    #     indeed a couple along x is not perpendicular to the x-line S1 (obs. 3).
    # corrected Sr3 = (0 0 1; 0 0 0): P=0; Q+L=0; R+L-M=0         -> reciprocal
    #     (a force along the z-axis: the "point at infinity on S3" construction).
    # Directions of Sr1, Sr2, Sr3 are y, x, z -> independent -> 3 system.
    for sr in (RRR_SR1, RRR_SR2, RRR_SR3):
        for s in (RRR_S1, RRR_S2, RRR_S3):
            assert rp(sr, s) == 0.0
    assert rp(RRR_SR3_MISPRINT, RRR_S1) == 1.0
    assert us.reciprocal_product(RRR_SR3_MISPRINT, RRR_S1) == pytest.approx(1.0)
    assert rank([RRR_SR1, RRR_SR2, RRR_SR3]) == 3


def test_rrr_general_reciprocal_system_matches_paper():
    S = system([RRR_S1, RRR_S2, RRR_S3])
    assert S.order == 3
    Sr = S.reciprocal()
    assert Sr.order == 3
    for sr in (RRR_SR1, RRR_SR2, RRR_SR3):
        assert Sr.contains(sr)
        assert us.reciprocal_product(sr, RRR_S1) == pytest.approx(0.0, abs=1e-12)
    assert not Sr.contains(RRR_SR3_MISPRINT)
    assert Sr == system([RRR_SR1, RRR_SR2, RRR_SR3])
    assert same_span(Sr.basis, [RRR_SR1, RRR_SR2, RRR_SR3])
    # no couple satisfies P = 0, Q = -L = 0, R = M - L = 0 with L=M=N=0 -> none
    assert Sr.translations == 0
    assert S.translations == 0  # three skew lines (regulus): no couple in the span


def test_rrr_general_reciprocal_lines_geometry():
    # Sr1 = (y; (0,0,1)): r x y = (-r_z, 0, r_x) = (0,0,1) -> r=(1,*,0): y-line through
    # (1,0,0); meets S1 at (1,0,0), meets S3 at (1,1,0), parallel to S2 => coplanar
    # with all three (obs. 1) -- the paper's line CD.
    assert np.allclose(lvec(Y, [1, 0, 0]), RRR_SR1)
    # Sr2 = (x; (0,-1,-1)): r x x = (0, r_z, -r_y) = (0,-1,-1) -> r=(*,1,-1): x-line
    # through (0,1,-1); meets S2 (y-line at x=0,z=-1) at (0,1,-1); meets S3 at (1,1,-1);
    # parallel to S1 -- the paper's line AB.
    assert np.allclose(lvec(X, [0, 1, -1]), RRR_SR2)


def test_rrr_general_interpretable_bases():
    S = system([RRR_S1, RRR_S2, RRR_S3])
    check_interpretable(S, 0, 3)
    # reciprocal: regulus complement, lines span it, no couples (shown above)
    check_interpretable(S.reciprocal(), 0, 3)


PAR_PTS = [np.array([0.0, 0.0, 0.0]), np.array([1.0, 0.0, 0.0]), np.array([0.3, 1.2, 0.0])]


def test_rrr_parallel_case():
    # Axes along z through non-collinear (x,y) points p_i: (z; (p_iy, -p_ix, 0)).
    # W = (L,M,N; P,Q,R): z.(P,Q,R) + (L,M,N).(p_y,-p_x,0) = R + L p_y - M p_x = 0 for
    # three non-collinear p (incl. the origin) -> R = 0, L = M = 0.
    # Reciprocal = {(0,0,N; P,Q,0)}: a z-line (any one, obs. 1) + couples x, y (obs. 3).
    # Motion: differences of the z-lines give couples (0; (dy,-dx,0)) -> 2 translations.
    S = system([lvec(Z, p) for p in PAR_PTS])
    assert S.order == 3
    assert S.translations == 2
    assert S.rotations == 1
    Sr = S.reciprocal()
    assert Sr.order == 3
    F1 = lvec(Z, [5.0, -4.0, 2.0])  # any line parallel to the axes
    M1, M2 = cvec(X), cvec([1.0, 1.0, 0.0])
    assert Sr == system([F1, M1, M2])
    assert Sr.translations == 2
    assert Sr.rotations == 1
    assert not Sr.contains(cvec(Z))
    check_interpretable(S, 2, 1)
    check_interpretable(Sr, 2, 1)


def test_rrr_coplanar_case():
    # Three non-parallel, non-concurrent lines in the plane z = 0:
    #   x-axis, y-axis, and the line through (1,0,0) with direction (1,-1,0).
    # A line in z = 0 with direction (a,b,0) through (x,y,0) has moment (0,0,xb-ya):
    # the span is {(a,b,0; 0,0,c)} (3-dim).  W = (L,M,N;P,Q,R) is reciprocal to it iff
    # a P + b Q + c N = 0 for all a,b,c -> P = Q = N = 0 -> {(L,M,0; 0,0,R)}: again the
    # lines of the plane, which contains the couple along z (L = M = 0).
    # Paper: two lines F1, F2 in the plane + a couple M1 perpendicular to the plane.
    lines = [lvec(X, ORG), lvec(Y, ORG), lvec([1, -1, 0], [1, 0, 0])]
    S = system(lines)
    assert S.order == 3
    # motion: the span contains (0,0,0;0,0,1): 1 translation (perpendicular to plane)
    assert S.translations == 1
    assert S.rotations == 2
    Sr = S.reciprocal()
    F1 = lvec([1, 2, 0], [0.5, -0.5, 0])
    F2 = lvec([-1, 1, 0], [2.0, 3.0, 0])
    M1 = cvec(Z)
    assert Sr == system([F1, F2, M1])
    assert Sr == S  # the planar line field is self-reciprocal
    assert Sr.translations == 1
    check_interpretable(S, 1, 2)
    check_interpretable(Sr, 1, 2)


def test_rrr_concurrent_case_is_spherical():
    # Three non-coplanar lines through c: reciprocal = every force through c (3.1.5).
    c = np.array([1.0, -2.0, 0.5])
    dirs = [X, np.array([1.0, 1.0, 0.0]), np.array([0.2, -0.4, 1.0])]
    S = system([lvec(d, c) for d in dirs])
    assert S.order == 3
    assert S.translations == 0
    Sr = S.reciprocal()
    assert Sr == us.pairs.spherical(c).constraint
    assert Sr == system([lvec(X, c), lvec(Y, c), lvec(Z, c)])
    assert Sr.translations == 0
    _, vecs = check_interpretable(Sr, 0, 3)
    for v in vecs:  # every basis line passes through c: moment about c is zero
        assert np.allclose(v[3:] - np.cross(c, v[:3]), 0, atol=1e-9 * np.linalg.norm(v))


def test_rrr_chain_reciprocal_is_intersection_of_pair_constraints():
    # 3.2: "the reciprocal screw system of a kinematic chain is the intersection of
    # reciprocal screw systems for every pair".
    r1 = us.pairs.revolute(X, ORG)
    r2 = us.pairs.revolute(Y, [0, 0, -1])
    r3 = us.pairs.revolute(Z, [1, 1, 0])
    inter = r1.constraint.intersection(r2.constraint).intersection(r3.constraint)
    assert inter == system([RRR_SR1, RRR_SR2, RRR_SR3])
    union = r1.motion.union(r2.motion).union(r3.motion)
    assert union == system([RRR_S1, RRR_S2, RRR_S3])
    assert union.reciprocal() == inter


# ---------------------------------------------------------------------------
# 3.2.2 UU, 3.2.3 US, 3.2.4 RS
# ---------------------------------------------------------------------------


def plane_intersection_line(n1, c1, n2, c2):
    """Direction and a point of the line {n1.x = n1.c1} cap {n2.x = n2.c2}."""
    d = np.cross(n1, n2)
    A = np.vstack([n1, n2, d])
    b = np.array([n1 @ c1, n2 @ c2, 0.0])
    return d, np.linalg.solve(A, b)


def uu_intersecting_geometry():
    c1 = np.array([0.3, -0.2, 0.5])
    c2 = np.array([1.1, 0.9, 2.4])
    n1 = np.array([0.0, 0.0, 1.0])
    n2 = np.array([1.0, 0.2, 1.0])
    a1 = np.array([1.0, 0.5, 0.0])  # a1, a2 _|_ n1
    a2 = np.cross(n1, a1) + 0.3 * a1
    b1 = np.cross(n2, [0.0, 1.0, 0.0])  # b1, b2 _|_ n2
    b2 = np.cross(n2, b1) - 0.7 * b1
    return c1, c2, n1, n2, (a1, a2), (b1, b2)


def test_uu_planes_intersecting():
    # F2: line through both centres -> meets all four axes (obs. 1).
    # F1: intersection line of the two universal-joint planes -> coplanar with the two
    #     axes of each joint.  Reciprocal 2-system = span{F1, F2}.
    c1, c2, n1, n2, (a1, a2), (b1, b2) = uu_intersecting_geometry()
    u1 = us.pairs.universal(a1, a2, c1)
    u2 = us.pairs.universal(b1, b2, c2)
    motion = u1.motion.union(u2.motion)
    assert motion.order == 4
    d, x0 = plane_intersection_line(n1, c1, n2, c2)
    F1 = lvec(d, x0)
    F2 = lvec(c2 - c1, c1)
    motion_rows = [lvec(a1, c1), lvec(a2, c1), lvec(b1, c2), lvec(b2, c2)]
    assert_reciprocal_to_all([F1, F2], motion_rows)
    cons = motion.reciprocal()
    assert cons.order == 2
    assert cons == system([F1, F2])
    assert cons == u1.constraint.intersection(u2.constraint)
    # F1, F2 are skew here, so the only lines of span{F1,F2} are F1 and F2:
    # (aF1 + bF2) o itself = 2ab F1 o F2 = 0 -> a = 0 or b = 0.
    assert abs(rp(F1, F2)) > 1e-3
    assert cons.translations == 0
    _, vecs = check_interpretable(cons, 0, 2)
    assert any(proportional(v, F1) for v in vecs)
    assert any(proportional(v, F2) for v in vecs)
    # Motion: couples (0;v) reciprocal to F1, F2 need v _|_ d and v _|_ (c2-c1):
    # one translation.
    assert motion.translations == 1
    assert motion.contains(cvec(np.cross(d, c2 - c1)))
    check_interpretable(motion, 1, 3)


def test_uu_simple_intersecting_planes_by_hand():
    # U1 at ORG in plane z=0 (axes x, y); U2 at (0,0,1) in plane x+z=1 (axes y, (1,0,-1)).
    # Planes meet in the y-line through (1,0,0): F1 = (y; (1,0,0) x y) = (0,1,0; 0,0,1).
    # Centres line: the z-axis, F2 = (0,0,1; 0,0,0).
    u1 = us.pairs.universal(X, Y, ORG)
    u2 = us.pairs.universal(Y, [1, 0, -1], [0, 0, 1])
    cons = u1.motion.union(u2.motion).reciprocal()
    assert cons == system([[0, 1, 0, 0, 0, 1], [0, 0, 1, 0, 0, 0]])


def test_uu_planes_parallel():
    # Both planes perpendicular to n.  F1: line through the centres; M1: couple along
    # n (perpendicular to all four axes, obs. 3).
    n = np.array([0.0, 0.0, 1.0])
    c1 = np.array([0.2, 0.1, 0.0])
    c2 = np.array([0.9, -0.4, 1.5])  # c2 - c1 not perpendicular to n
    a1, a2 = X, np.array([1.0, 1.0, 0.0])
    b1, b2 = Y, np.array([1.0, -2.0, 0.0])
    u1 = us.pairs.universal(a1, a2, c1)
    u2 = us.pairs.universal(b1, b2, c2)
    motion = u1.motion.union(u2.motion)
    assert motion.order == 4
    F1 = lvec(c2 - c1, c1)
    M1 = cvec(n)
    cons = motion.reciprocal()
    assert cons == system([F1, M1])
    assert cons.translations == 1
    assert cons.rotations == 1
    # F1 + t M1 = (d; c1 x d + t n) has pitch t (d.n)/|d|^2 != 0 for t != 0: the only
    # line in the span is F1 itself.
    _, vecs = check_interpretable(cons, 1, 1)
    assert proportional(vecs[0], M1)
    assert proportional(vecs[1], F1)
    # motion couples: (0;v) needs only v _|_ (c2 - c1) (couple o couple = 0): 2.
    assert motion.translations == 2
    assert motion.rotations == 2
    check_interpretable(motion, 2, 2)


def test_us_chain():
    # U at c1 (axes a1, a2), S at c2 (c2 off the U plane): 5 system; the reciprocal
    # 1 system is the line through both centres (meets every one of the 5 axes).
    c1 = np.array([0.0, 0.0, 0.0])
    c2 = np.array([0.4, 1.0, 2.0])
    a1, a2 = X, Y
    chain = us.pairs.universal(a1, a2, c1).motion.union(us.pairs.spherical(c2).motion)
    assert chain.order == 5
    cons = chain.reciprocal()
    assert cons.order == 1
    F = lvec(c2 - c1, c1)
    assert cons == system([F])
    assert cons.contains(us.line(c2 - c1, c2))
    (b,), (v,) = check_interpretable(cons, 0, 1)
    assert proportional(v, F)
    # motion couples: (0;v) with v _|_ (c2 - c1) -> 2 translations
    assert chain.translations == 2
    check_interpretable(chain, 2, 3)


def test_rs_chain():
    # R axis a through p, S centre c off the axis: 4 system; reciprocal 2 system: the
    # planar pencil through c in the plane Pi containing the axis and c.
    a = np.array([0.0, 1.0, 1.0]) / np.sqrt(2)
    p = np.array([1.0, 0.0, 0.0])
    c = np.array([2.0, 3.0, -1.0])
    normal = np.cross(a, c - p)  # normal of Pi
    chain = us.pairs.revolute(a, p).motion.union(us.pairs.spherical(c).motion)
    assert chain.order == 4
    cons = chain.reciprocal()
    assert cons.order == 2
    F1 = lvec(a, c)  # parallel to the R axis through c
    F2 = lvec(c - p, c)  # through c and the axis point p (lies in Pi, meets the axis)
    assert_reciprocal_to_all([F1, F2], [lvec(a, p), lvec(X, c), lvec(Y, c), lvec(Z, c)])
    assert cons == system([F1, F2])
    # every member of a planar pencil (s; c x s), s in Pi, is a line through c in Pi
    _, vecs = check_interpretable(cons, 0, 2)
    for v in vecs:
        assert abs(v[:3] @ normal) < 1e-9 * np.linalg.norm(v[:3]) * np.linalg.norm(normal)
        assert np.allclose(v[3:], np.cross(c, v[:3]), atol=1e-9 * np.linalg.norm(v))
    # motion couple: only along the normal of Pi
    assert chain.translations == 1
    assert chain.contains(cvec(normal))
    check_interpretable(chain, 1, 3)


# ---------------------------------------------------------------------------
# 4.1 Mobility of a rigid cube
# ---------------------------------------------------------------------------
# Frame at D, y along DC, z along DA (unit cube).  A = (0,0,1), C = (0,1,0),
# B = (0,1,1); face ABCD is the plane x = 0.  The printed S4 passes through
# (-1,1,0) (r x z = (r_y, -r_x, 0) = (1,1,0)), so the cube occupies x in [-1, 0].
CUBE_A = np.array([0.0, 0.0, 1.0])
CUBE_B = np.array([0.0, 1.0, 1.0])
CUBE_C = np.array([0.0, 1.0, 0.0])
CUBE_D = np.zeros(3)

CUBE1_S = np.array(
    [
        [0, 1, 0, -1, 0, 0],
        [0, 0, 1, 0, 0, 0],
        [0, 0, 1, 1, 0, 0],
        [0, 0, 1, 1, 1, 0],
    ],
    dtype=float,
)


def test_cube_example1_printed_forces_geometry():
    # S1: r x y = (-r_z, 0, r_x) = (-1,0,0) -> through A = (0,0,1), along y (edge AB).
    # S2: z-line through D (edge DA).  S3: z-line through C (edge CB).
    # S4: z-line through the vertex (-1,1,0).
    assert np.allclose(lvec(Y, CUBE_A), CUBE1_S[0])
    assert np.allclose(lvec(Z, CUBE_D), CUBE1_S[1])
    assert np.allclose(lvec(Z, CUBE_C), CUBE1_S[2])
    assert np.allclose(lvec(Z, [-1, 1, 0]), CUBE1_S[3])


def test_cube_example1_pure_forces():
    # W = (L,M,N;P,Q,R):
    #   S1: -L + Q = 0;  S2: R = 0;  S3: L + R = 0;  S4: L + M + R = 0
    #   -> R = 0, L = 0, Q = 0, M = 0: {(0,0,N; P,0,0)}, 2 system.
    # Sr1 = (0 0 1; 1 0 0): z-line through (0,1,0) i.e. CB, in plane ABCD (rotation R).
    # Sr2 = (0 0 0; 1 0 0): couple along x (translation T).  1R1T.
    S = system(CUBE1_S)
    assert S.order == 4
    Sr = S.reciprocal()
    assert Sr.order == 2
    sr1 = np.array([0, 0, 1, 1, 0, 0], dtype=float)
    sr2 = np.array([0, 0, 0, 1, 0, 0], dtype=float)
    assert_reciprocal_to_all([sr1, sr2], CUBE1_S)
    assert Sr == system([sr1, sr2])
    assert Sr.translations == 1
    assert Sr.rotations == 1
    # any z-line in the plane x = 0 is a reciprocal line (paper: "parallel to F2, F3, F4
    # and contained in plane ABCD")
    assert Sr.contains(lvec(Z, [0, 0.37, 5]))
    assert not Sr.contains(lvec(Z, [-1, 0, 0]))
    basis, vecs = check_interpretable(Sr, 1, 1)
    assert proportional(vecs[0], cvec(X))
    assert np.allclose(np.cross(vecs[1][:3], Z), 0)  # along z
    assert basis[1].point[0] == pytest.approx(0.0, abs=1e-9)  # in the plane x = 0


def test_cube_example1_constraint_counts():
    # S3 - S2 = (0;1,0,0), S4 - S3 = (0;0,1,0): the four forces span two couples.
    # (Check: couples (0;v) reciprocal to Sr1, Sr2 need v_z = 0 -> exactly 2.)
    S = system(CUBE1_S)
    assert S.translations == 2
    assert S.rotations == 2
    check_interpretable(S, 2, 2)


def test_cube_example2_pure_moments():
    # Three couples in independent directions (edge directions x, y, z).  No line is
    # perpendicular to all three (obs. 3), every couple is reciprocal (obs. 2):
    # reciprocal = all couples, 3T.
    S = system([cvec(X), cvec(Y), cvec(Z)])
    assert S.order == 3
    assert S.translations == 3
    Sr = S.reciprocal()
    assert Sr.order == 3
    assert Sr == system([cvec(X), cvec(Y), cvec(Z)])
    assert Sr.translations == 3
    assert Sr.rotations == 0
    check_interpretable(Sr, 3, 0)


def test_cube_example3_hybrid_constraints():
    # Forces parallel to edges at vertices: F1 along x through A, F2 along y through D
    # (edge DC); moments M1 || z (in plane ABCD), M2 || x, M3 || y.
    # F1 = (x; A x x) = (1,0,0; 0,1,0); F2 = (0,1,0; 0,0,0).
    # W = (L,M,N;P,Q,R): moments force L = M = N = 0; F1 -> P = 0; F2 -> Q = 0.
    # Reciprocal = couple along z: in plane ABCD, parallel to M1, perpendicular to both
    # forces -> 1T.
    F1 = lvec(X, CUBE_A)
    F2 = lvec(Y, CUBE_D)
    assert np.allclose(F1, [1, 0, 0, 0, 1, 0])
    rows = [F1, F2, cvec(Z), cvec(X), cvec(Y)]
    S = system(rows)
    assert S.order == 5
    Sr = S.reciprocal()
    assert Sr.order == 1
    T = cvec(Z)
    assert Sr == system([T])
    assert Sr.translations == 1
    assert Sr.rotations == 0
    (b,), (v,) = check_interpretable(Sr, 1, 0)
    assert proportional(v, T)
    assert b.pitch == np.inf
    assert S.translations == 3
    check_interpretable(S, 3, 2)


# ---------------------------------------------------------------------------
# Counting translations / rotations for parallel revolute axes
# ---------------------------------------------------------------------------


def test_two_parallel_revolutes_are_1t1r():
    # (z; p1 x z) - (z; p2 x z) = (0; (p1-p2) x z): one couple, one rotation.
    S = us.pairs.revolute(Z, [0, 0, 0]).motion.union(us.pairs.revolute(Z, [1, 2, 0]).motion)
    assert S.order == 2
    assert S.translations == 1
    assert S.rotations == 1
    assert S.contains(cvec(np.cross([1, 2, 0], Z)))
    check_interpretable(S, 1, 1)


def test_three_parallel_noncoplanar_revolutes_are_2t1r():
    S = us.ScrewSystem(np.array([lvec(Z, p) for p in PAR_PTS]))
    assert (S.order, S.translations, S.rotations) == (3, 2, 1)


def test_three_parallel_coplanar_revolutes_are_only_1t1r():
    # z-lines in the plane x = 0: (z; (r_y, 0, 0)) -> span of dimension 2 only.
    S = us.ScrewSystem(np.array([lvec(Z, [0, y, 0]) for y in (0.0, 1.0, 2.5)]))
    assert (S.order, S.translations, S.rotations) == (2, 1, 1)
